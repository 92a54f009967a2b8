// Binary save/load and VTK export of control spaces.

#include "acsmesh/control_space_io.hpp"

#include "acsmesh/input_error.hpp"
#include "acsmesh/uniform_grid_control_space.hpp"
#include "acs_test_support.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>

namespace acsmesh {
namespace {

using testing::sphere_sources;
using testing::unit_box;

OctreeControlSpace small_space(int sources) {
  ControlSpaceParameters p;
  p.h_max = 0.3;
  p.h_min = 1e-4;
  p.root_cells = 8;
  OctreeControlSpace cs(unit_box(), p);
  cs.build(sphere_sources(sources, 51, 0.02), BuildMethod::kIntersection);
  return cs;
}

// Re-seals a payload edit with a valid checksum so the structural checks behind it run.
void reseal(std::vector<std::uint8_t>& b) {
  std::uint64_t size;
  std::memcpy(&size, b.data() + 8, 8);
  if (16 + size + 8 != b.size()) return;
  const std::uint64_t c = control_space_checksum(std::span(b).subspan(16, size));
  std::memcpy(b.data() + 16 + size, &c, 8);
}

TEST(AcsIo, RoundTripIsBitExact) {
  const OctreeControlSpace cs = small_space(200);
  const std::vector<std::uint8_t> bytes = serialize_control_space(cs);
  const OctreeControlSpace back = deserialize_control_space(bytes);
  EXPECT_EQ(serialize_control_space(back), bytes);
  EXPECT_EQ(back.stats().leaves, cs.stats().leaves);
  EXPECT_EQ(back.stats().nodes, cs.stats().nodes);
  EXPECT_TRUE(back.is_balanced());
  std::mt19937_64 rng(3);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d p = testing::random_point(rng, cs.box());
    EXPECT_EQ(back.length_form_at(p), cs.length_form_at(p)) << i;
  }
  // Through a file as well.
  const auto path = std::filesystem::temp_directory_path() / "acs_io_roundtrip.acsm";
  save_control_space(cs, path);
  EXPECT_EQ(serialize_control_space(load_control_space(path)), bytes);
  std::filesystem::remove(path);
}

TEST(AcsIo, EveryTruncationIsAnInputError) {
  const std::vector<std::uint8_t> bytes = serialize_control_space(small_space(20));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::span<const std::uint8_t> cut(bytes.data(), n);
    EXPECT_THROW(deserialize_control_space(cut), InputError) << n;
  }
}

TEST(AcsIo, RandomByteFlipsNeverCrash) {
  const std::vector<std::uint8_t> bytes = serialize_control_space(small_space(20));
  std::mt19937_64 rng(77);
  int errors = 0, loads = 0;
  for (int i = 0; i < 400; ++i) {
    std::vector<std::uint8_t> b = bytes;
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng);
    b[at] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    // Half of them re-sealed so that the checks behind the checksum see the damage.
    if (i % 2) reseal(b);
    try {
      const OctreeControlSpace cs = deserialize_control_space(b);
      EXPECT_TRUE(cs.is_balanced());
      EXPECT_TRUE(cs.metric_at(Eigen::Vector3d(0.5, 0.5, 0.5)).problem().empty());
      ++loads;
      // Only a re-sealed edit can pass: the checksum catches every unsealed one.
      EXPECT_EQ(i % 2, 1) << "unsealed flip at byte " << at << " loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("byte "), std::string::npos) << e.what();
      ++errors;
    }
  }
  EXPECT_GE(errors, 200);
  RecordProperty("valid_loads_after_flip", loads);
}

TEST(AcsIo, HeaderProblemsNameTheirByte) {
  std::vector<std::uint8_t> b = serialize_control_space(small_space(20));
  auto kind_of = [](const std::vector<std::uint8_t>& x) {
    try {
      deserialize_control_space(x);
    } catch (const InputError& e) {
      return e.kind();
    }
    return InputError::Kind::kIo;  // "no error" marker
  };
  auto bad_magic = b;
  bad_magic[0] = 'X';
  EXPECT_EQ(kind_of(bad_magic), InputError::Kind::kUnknownFormat);
  auto bad_version = b;
  bad_version[4] = 9;
  EXPECT_EQ(kind_of(bad_version), InputError::Kind::kUnknownFormat);
  auto huge = b;
  huge[15] = 0x7f;  // payload size ~ 2^63
  EXPECT_EQ(kind_of(huge), InputError::Kind::kTruncated);
  auto flipped = b;
  flipped[40] ^= 1;
  EXPECT_EQ(kind_of(flipped), InputError::Kind::kMalformed);  // checksum
  auto trailing = b;
  trailing.push_back(0);
  EXPECT_EQ(kind_of(trailing), InputError::Kind::kMalformed);
  // A non-SPD node tensor behind a valid checksum: the last node's t00 made negative.
  auto neg = b;
  const double v = -1.0;
  std::memcpy(neg.data() + neg.size() - 8 - 6 * 8, &v, 8);
  reseal(neg);
  EXPECT_EQ(kind_of(neg), InputError::Kind::kInvalidParameter);
}

TEST(AcsIo, VtuListsEveryLeafAsAHexahedronWithTensors) {
  const OctreeControlSpace cs = small_space(50);
  const std::string vtu = control_space_vtu(cs);
  const ControlSpaceStats st = cs.stats();
  EXPECT_NE(vtu.find("NumberOfPoints=\"" + std::to_string(st.nodes) + "\""), std::string::npos);
  EXPECT_NE(vtu.find("NumberOfCells=\"" + std::to_string(st.leaves) + "\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"T\" NumberOfComponents=\"9\""), std::string::npos);
  std::size_t hexes = 0;
  for (std::size_t at = vtu.find("\n12\n"); at != std::string::npos; at = vtu.find("\n12\n", at + 1)) ++hexes;
  EXPECT_EQ(hexes, st.leaves);
  // The oracle grid exports through the same interface.
  ControlSpaceParameters p;
  p.h_max = 0.3;
  const UniformGridControlSpace grid(unit_box(), p, 4);
  EXPECT_NE(control_space_vtu(grid).find("NumberOfCells=\"27\""), std::string::npos);
}

}  // namespace
}  // namespace acsmesh
