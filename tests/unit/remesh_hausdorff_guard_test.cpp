// The loop's Hausdorff guard on chords that cross a crease too gentle to be a feature: such a
// chord is farthest from the input at the crease, which can lie near one of its ends, where
// the midpoint alone does not see it (bunny's base at `--hausdorff 1e-3` ended 0.124 % D from
// the input with midpoints alone, for a 0.1 % request).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "acsmesh/triangle_bvh.hpp"
#include "remesh/remesh_state.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

// A 1 × 1 plate of 40 × 40 cells folded along a line zig-zagging between x = 0.4 and 0.5 across
// rows: a zig-zag crease turning 35° (below the 60° sharp angle of feature detection), so
// chords cross it at every position along them.
PolygonSoup plate_with_a_gentle_zigzag_crease() {
  constexpr int n = 40;
  PolygonSoup soup = testing::flat_grid_plate(n, 1.0 / n);
  const double slope = std::tan(35.0 * M_PI / 180.0);
  for (auto& p : soup.points) {
    const double crease = 0.4 + 0.1 * std::abs(std::fmod(4.0 * p.y(), 2.0) - 1.0);
    p.z() = slope * std::max(0.0, p.x() - crease);
  }
  return soup;
}

// The largest distance from the input of points spread over the output's triangles (every
// triangle sampled on a barycentric grid of step 1/16, which includes its edges).
double dense_distance_to_input(const TriMesh& out, const ReferenceGeometry& ref) {
  const TriangleBvh& input = ref.input_triangles();
  constexpr int kSteps = 16;
  double worst = 0.0;
  for (auto f : out.faces()) {
    std::array<Eigen::Vector3d, 3> c;
    int k = 0;
    for (auto v : out.fv_range(f)) c[k++] = to_eigen(out.point(v));
    for (int i = 0; i <= kSteps; ++i) {
      for (int j = 0; i + j <= kSteps; ++j) {
        const double u = double(i) / kSteps, w = double(j) / kSteps;
        const Eigen::Vector3d q = (1 - u - w) * c[0] + u * c[1] + w * c[2];
        worst = std::max(worst, std::sqrt(input.closest_point(q).squared_distance));
      }
    }
  }
  return worst;
}

// The guard checks each new chord at its midpoint and quarter points, so every edge the loop's
// operators and the cleanup leave holds them within the tolerance; with the midpoint alone,
// edges here end with a quarter point beyond it. For a chord whose distance profile is a single
// tent from end to end (one crease across it) that keeps the peak within 4/3 of the tolerance.
// A chord running along the zig-zag rises only from somewhere along it and may peak a little
// farther: 1.44 × the tolerance, at 0.81 of an edge, once feature curves were thinned; the
// midpoint alone gave 1.40 then and 1.42 before. The far-input refinement is left out here: it
// may keep a chord beyond the tolerance where the face it splits was farther already
// (remesh_far_input_test.cpp); the whole remesh is held to the dense bound below.
TEST(RemeshHausdorffGuard, AChordAcrossAGentleCreaseStaysNearTheInputAlongItsLength) {
  const double tolerance = 0.004;
  auto p = testing::uniform_pipeline(plate_with_a_gentle_zigzag_crease(), 0.3);
  RemeshParameters params;
  params.hausdorff_tolerance = tolerance;
  remesh_ops::RemeshState s(p.triangles.mesh, *p.reference, *p.cs, params);
  remesh_ops::initialise_from_start(s, p.triangles);
  for (int pass = 0; pass < params.max_passes; ++pass) {
    remesh_ops::split_long_edges(s);
    remesh_ops::collapse_short_edges(s);
    remesh_ops::smooth_vertices(s);
    remesh_ops::flip_edges(s);
    s.compact();
  }
  remesh_ops::clean_low_quality(s);
  s.compact();
  // The plate was coarsened across the crease, not left as it came.
  EXPECT_LT(s.mesh.n_faces(), 1600u);
  EXPECT_LE(testing::max_guard_point_distance(s.mesh, *p.reference), tolerance * (1 + 1e-9));
}

TEST(RemeshHausdorffGuard, TheWholeRemeshAcrossAGentleCreaseStaysNearTheInput) {
  const double tolerance = 0.004;
  auto p = testing::uniform_pipeline(plate_with_a_gentle_zigzag_crease(), 0.3);
  RemeshParameters params;
  params.hausdorff_tolerance = tolerance;
  const RemeshResult r = testing::run_remesh(p, params);
  EXPECT_LT(r.mesh.n_faces(), 1600u);
  EXPECT_LE(dense_distance_to_input(r.mesh, *p.reference), 1.5 * tolerance);
  EXPECT_EQ(testing::boundary_loops(r.mesh), 1);
  EXPECT_GT(testing::min_alpha(r.mesh, *p.cs, *p.reference), 0.0);
}

}  // namespace
}  // namespace acsmesh
