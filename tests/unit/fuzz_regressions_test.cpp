// Replays the fuzzers' committed crash reproducers (fuzz/regressions/<target>/*) through the
// same code the engine's fuzz targets run (fuzz/*_fuzz_support.hpp), so every bug the fuzzers
// found stays fixed in the normal build too, without clang or libFuzzer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "control_space_fuzz_support.hpp"
#include "mesh_fuzz_support.hpp"

namespace acsmesh {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> reproducers(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(ACSMESH_FUZZ_REGRESSIONS_DIR) / target;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
  }
  return files;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void replay_mesh(const std::string& target, MeshFormat format) {
  fuzz::quiet_openmesh();
  for (const fs::path& p : reproducers(target)) {
    SCOPED_TRACE(p.string());
    EXPECT_STREQ(fuzz::run_mesh_input(format, bytes_of(p)), "");
  }
}

TEST(FuzzRegressions, DracoDecode) {
  replay_mesh("draco_decode_fuzzer", MeshFormat::kDraco);
}
TEST(FuzzRegressions, ObjReader) {
  replay_mesh("obj_reader_fuzzer", MeshFormat::kObj);
}
TEST(FuzzRegressions, OffReader) {
  replay_mesh("off_reader_fuzzer", MeshFormat::kOff);
}
TEST(FuzzRegressions, PlyReader) {
  replay_mesh("ply_reader_fuzzer", MeshFormat::kPly);
}
TEST(FuzzRegressions, StlReader) {
  replay_mesh("stl_reader_fuzzer", MeshFormat::kStl);
}

TEST(FuzzRegressions, ControlSpaceLoader) {
  for (const fs::path& p : reproducers("control_space_loader_fuzzer")) {
    SCOPED_TRACE(p.string());
    const std::string b = bytes_of(p);
    EXPECT_STREQ(
        fuzz::run_control_space_input({reinterpret_cast<const std::uint8_t*>(b.data()), b.size()}),
        "");
  }
}

}  // namespace
}  // namespace acsmesh
