// Far-input refinement: with a Hausdorff tolerance, input vertices the loop's output passes
// farther than the tolerance (a bump on a plate that the collapses flatten) are brought
// back within it by splitting the output edges beside them, a spike narrower than any
// reference patch by a split at its tip, and a groove the output spans by splits whose chords
// are no farther from the input than the face they replace.

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "acsmesh/triangle_bvh.hpp"
#include "remesh_plate_run.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

// A 1 × 1 plate of 40 × 40 cells with a smooth bump `height` high and about 0.2 wide.
PolygonSoup plate_with_a_bump(double height) {
  constexpr int n = 40;
  PolygonSoup soup = testing::flat_grid_plate(n, 1.0 / n);
  for (auto& p : soup.points) {
    const double r2 = (p.x() - 0.5) * (p.x() - 0.5) + (p.y() - 0.5) * (p.y() - 0.5);
    p.z() = height * std::exp(-r2 / (2 * 0.05 * 0.05));
  }
  return soup;
}

// The same plate, flat, with one input vertex raised `height`: a spike two cells wide.
PolygonSoup plate_with_a_spike(double height) {
  constexpr int n = 40;
  PolygonSoup soup = testing::flat_grid_plate(n, 1.0 / n);
  for (auto& p : soup.points) {
    if (std::abs(p.x() - 17.0 / n) < 1e-9 && std::abs(p.y() - 23.0 / n) < 1e-9) p.z() = height;
  }
  return soup;
}

// The same plate, flat, with a smooth groove along y at x = 0.515, `depth` deep and about
// 0.03 wide.
PolygonSoup plate_with_a_groove(double depth) {
  constexpr int n = 40;
  PolygonSoup soup = testing::flat_grid_plate(n, 1.0 / n);
  for (auto& p : soup.points) {
    const double u = (p.x() - 0.515) / 0.03;
    p.z() = -depth * std::exp(-u * u);
  }
  return soup;
}

// The largest distance of an input vertex from the output surface.
double backward_distance(const TriMesh& out, const ReferenceGeometry& ref) {
  const TriangleBvh bvh(out);
  double worst = 0.0;
  for (const Eigen::Vector3d& p : ref.input_points()) {
    worst = std::max(worst, std::sqrt(bvh.closest_point(p).squared_distance));
  }
  return worst;
}

// Remeshes a plate at uniform size 0.3 with a 2.5e-3 tolerance: the input within it of the
// output and the output within it of the input, one boundary loop, no inverted triangle.
void expect_plate_within_the_tolerance(PolygonSoup plate) {
  const double tolerance = 0.0025;
  auto p = testing::uniform_pipeline(std::move(plate), 0.3);
  RemeshParameters params;
  params.hausdorff_tolerance = tolerance;
  const RemeshResult r = testing::run_remesh(p, params);
  EXPECT_LE(backward_distance(r.mesh, *p.reference), tolerance * (1 + 1e-9));
  EXPECT_LE(testing::max_distance_to_input(r.mesh, *p.reference), tolerance * (1 + 1e-9));
  EXPECT_EQ(testing::boundary_loops(r.mesh), 1);
  EXPECT_GT(testing::min_alpha(r.mesh, *p.cs, *p.reference), 0.0);
}

TEST(RemeshFarInput, ABumpBetweenOutputVerticesIsBroughtWithinTheTolerance) {
  expect_plate_within_the_tolerance(plate_with_a_bump(0.02));
}

// A split at the midpoint of the output edge nearest the spike does not bring its tip nearer
// (with midpoints alone it ends 3.4e-3 from the output); the stalled tip is then split onto
// itself.
TEST(RemeshFarInput, ASpikeNarrowerThanThePatchesIsReachedAtItsTip) {
  expect_plate_within_the_tolerance(plate_with_a_spike(0.02));
}

// The output spans the groove: every split towards its bottom makes a chord to an opposite
// corner that stays beyond the tolerance (with the loop's guard alone the bottom stayed 4.3e-3
// from the output). The refinement takes such a chord when it is no farther from the input
// than the face it replaces.
TEST(RemeshFarInput, AGrooveTheOutputSpansIsReached) {
  expect_plate_within_the_tolerance(plate_with_a_groove(0.005));
}

// The second run after a record measures only the input vertices whose nearness may have gone
// with the triangles changed since; it must split exactly as measuring all of them does. On
// the wavy plate after one collapse sweep, with some output vertices lifted between the runs
// so that input vertices near them only become far (taking only the record's far ones misses
// them).
TEST(RemeshFarInput, ARecordedRunLeavesTheSameMeshAsMeasuringAll) {
  constexpr double kTolerance = 2e-4;
  std::size_t splits[2][2] = {{0, 0}, {0, 0}};
  testing::OperatorRun runs[2];
  for (int recorded = 0; recorded < 2; ++recorded) {
    runs[recorded] = testing::run_on_wavy_plate(2, kTolerance, [&](remesh_ops::RemeshState& s) {
      remesh_ops::collapse_short_edges(s);
      remesh_ops::FarInputRecord record;
      remesh_ops::FarInputRecord* r = recorded ? &record : nullptr;
      splits[recorded][0] = remesh_ops::refine_far_input(s, 0.0, r);
      if (recorded) {
        EXPECT_TRUE(record.valid);
      }
      int k = 0;
      for (auto v : s.mesh.vertices()) {
        if (s.is_feature(v) || ++k % 40 != 0) continue;
        s.stamps.tick();
        s.mesh.set_point(v, s.mesh.point(v) + TriMesh::Point(0, 0, 1.3 * kTolerance));
        s.stamps.changed(v);
      }
      splits[recorded][1] = remesh_ops::refine_far_input(s, 0.0, r);
      return splits[recorded][1];
    });
  }
  EXPECT_GT(splits[0][0], 0u);
  EXPECT_GT(splits[0][1], 0u);
  EXPECT_EQ(splits[0][0], splits[1][0]);
  EXPECT_EQ(splits[0][1], splits[1][1]);
  testing::expect_same_run(runs[0], runs[1]);
}

}  // namespace
}  // namespace acsmesh
