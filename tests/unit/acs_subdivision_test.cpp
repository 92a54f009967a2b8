#include "acs/octree_data.hpp"

#include "acs_test_support.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <random>

namespace acsmesh::acs {
namespace {

// A leaf's table of real points at its child positions, or none.
std::optional<Subdivision> table(const OctreeData& d, std::int32_t leaf) {
  const Cell& c = d.cells[leaf];
  if (c.sub < 0) return std::nullopt;
  return d.subdiv[c.sub];
}

// split() updates the tables of the same-level leaves around the split one from the points
// they share; they must be what a lookup of all 27 points gives (refresh_subdivision), after
// many splits of random leaves with the balancing splits they cause.
TEST(AcsSubdivision, TablesKeptBySplitsEqualFullLookups) {
  OctreeData d;
  const ControlSpaceParameters p = acsmesh::testing::test_parameters();
  d.init(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.7, 0.5)), p);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<> u(0.0, 1.0);
  std::size_t with_table = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d g(u(rng) * d.extent[0], u(rng) * d.extent[1], u(rng) * d.extent[2]);
    const std::int32_t leaf = d.locate(g);
    if (d.cells[leaf].level < 6) d.split(leaf, nullptr, nullptr);
  }
  OctreeData looked_up = d;
  for (std::size_t c = 0; c < d.cells.size(); ++c) {
    looked_up.refresh_subdivision(static_cast<std::int32_t>(c));
  }
  for (std::size_t c = 0; c < d.cells.size(); ++c) {
    if (!d.is_leaf(static_cast<std::int32_t>(c))) continue;
    const auto kept = table(d, static_cast<std::int32_t>(c));
    ASSERT_EQ(kept, table(looked_up, static_cast<std::int32_t>(c))) << "leaf " << c;
    with_table += kept.has_value();
  }
  EXPECT_GT(with_table, 100u);
  EXPECT_TRUE(d.balanced());
}

}  // namespace
}  // namespace acsmesh::acs
