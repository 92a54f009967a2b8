// Collapses within regions (collapse_within_regions.cpp): the wavy plate (8 281 vertices) cut
// into regions of 512 vertices (or of an eighth of its vertices under the default cap), whose
// deep edges are collapsed region by region in parallel. The result must not depend on the thread
// count, the regions' collapses must keep the Hausdorff guard's promise, and the sweep with regions
// must collapse about as much as without.

#include <gtest/gtest.h>

#include <cstddef>

#include "remesh/remesh_state.hpp"
#include "remesh_plate_run.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

constexpr std::size_t kRegionVertices = 512;  // 16 regions on the plate

struct RegionRun {
  testing::OperatorRun run;
  long euler = 0;
  int boundary_loops = 0;
  double guard_distance = 0.0;  // largest distance of a live edge's guard point from the input
};

// op(RemeshState&) runs with regions of `per_region` vertices and returns its count.
template <typename Operator>
RegionRun run_with_regions(std::size_t per_region, int threads, double hausdorff, Operator op) {
  RegionRun r;
  r.run = testing::run_on_wavy_plate(threads, hausdorff, [&](remesh_ops::RemeshState& s) {
    s.collapse_region_vertices = per_region;
    const std::size_t count = op(s);
    r.guard_distance = testing::max_guard_point_distance(s.mesh, s.ref);
    s.compact();
    r.euler = testing::euler_characteristic(s.mesh);
    r.boundary_loops = testing::boundary_loops(s.mesh);
    return count;
  });
  return r;
}

RegionRun regions_only(int threads, double hausdorff, std::size_t per_region = kRegionVertices) {
  return run_with_regions(per_region, threads, hausdorff, [](remesh_ops::RemeshState& s) {
    return remesh_ops::collapse_within_regions(s);
  });
}

RegionRun whole_sweep(std::size_t per_region, double hausdorff) {
  return run_with_regions(per_region, 2, hausdorff, [](remesh_ops::RemeshState& s) {
    return remesh_ops::collapse_short_edges(s);
  });
}

TEST(RemeshCollapseRegions, TheRegionsGiveTheSameMeshForAnyThreadCount) {
  const RegionRun one = regions_only(1, 0.0);
  ASSERT_GT(one.run.count, 2000u);  // the regions did most of the work
  // Still a disc: regions that wrote each other's elements would tear or fold the plate.
  EXPECT_EQ(one.euler, 1);
  EXPECT_EQ(one.boundary_loops, 1);
  testing::expect_same_run(regions_only(2, 0.0).run, one.run);
  testing::expect_same_run(regions_only(4, 0.0).run, one.run);
}

TEST(RemeshCollapseRegions, AMeshUnderFourTimesTheCapIsStillCutIntoEighths) {
  // The default cap (16 384 vertices) is about twice the plate: its regions hold an eighth of
  // the live vertices instead, so the plate still collapses in parallel.
  const std::size_t cap = RemeshParameters{}.collapse_region_vertices;
  ASSERT_GT(4 * cap, 8281u);
  const RegionRun one = regions_only(1, 0.0, cap);
  ASSERT_GT(one.run.count, 2000u);
  EXPECT_EQ(one.euler, 1);
  EXPECT_EQ(one.boundary_loops, 1);
  testing::expect_same_run(regions_only(2, 0.0, cap).run, one.run);
}

TEST(RemeshCollapseRegions, TheRegionsKeepTheHausdorffGuard) {
  // A tolerance below the waves' sagitta at the collapsed sizes: the guard refuses some.
  constexpr double kTolerance = 1e-3;
  const RegionRun unguarded = regions_only(2, 0.0);
  const RegionRun guarded = regions_only(2, kTolerance);
  ASSERT_LT(guarded.run.count, unguarded.run.count);
  EXPECT_GT(unguarded.guard_distance, kTolerance);
  EXPECT_LE(guarded.guard_distance, kTolerance);
  const RegionRun sweep = whole_sweep(kRegionVertices, kTolerance);
  EXPECT_LE(sweep.guard_distance, kTolerance);
}

TEST(RemeshCollapseRegions, TheSweepWithRegionsCollapsesAboutAsMuchAsWithout) {
  for (double tolerance : {0.0, 1e-3}) {
    const RegionRun with = whole_sweep(kRegionVertices, tolerance);
    const RegionRun without = whole_sweep(0, tolerance);
    // The sweep after the regions takes the edges along their borders.
    EXPECT_NEAR(static_cast<double>(with.run.count), static_cast<double>(without.run.count),
                0.03 * static_cast<double>(without.run.count))
        << "tolerance " << tolerance;
    EXPECT_EQ(with.euler, 1);
    EXPECT_EQ(with.boundary_loops, 1);
  }
}

}  // namespace
}  // namespace acsmesh
