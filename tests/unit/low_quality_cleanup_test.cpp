// The low-quality cleanup after the remeshing loop: with no loop pass at all (max_passes 0) it
// alone must remove deliberate slivers of a flat plate (a cap on the boundary, a cap inside, a
// needle) while keeping the boundary, its corners and the plane; and a strip of needles between
// corners, which no midpoint split can mend, gets a vertex off the strip's line.

#include <gtest/gtest.h>

#include <cmath>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/remesh_pipeline.hpp"
#include "prep_test_support.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

// A 1×1 grid plate (spacing 0.1, two triangles a cell) with three vertices moved to make
// slivers: one right beside the bottom boundary (caps on a feature edge, which no flip may
// cut), one almost on an interior diagonal (caps), one almost onto its neighbour (a needle).
PolygonSoup plate_with_slivers() {
  const int n = 10;
  PolygonSoup soup = testing::flat_grid_plate(n, 0.1);
  auto at = [&](int i, int j) -> Eigen::Vector3d& { return soup.points[j * (n + 1) + i]; };
  at(3, 1) = Eigen::Vector3d(0.25, 0.004, 0.0);   // over the boundary edge (2,0)-(3,0)
  at(5, 5) = Eigen::Vector3d(0.455, 0.545, 0.0);  // 0.007 from the diagonal (4,5)-(5,6)
  at(7, 6) = Eigen::Vector3d(0.795, 0.6, 0.0);    // 0.005 from (8,6)
  return soup;
}

TEST(RemeshCleanup, RemovesSliversAndKeepsTheBoundary) {
  auto p = testing::uniform_pipeline(plate_with_slivers(), 0.12);
  ASSERT_LT(testing::min_alpha(p.triangles.mesh, *p.cs, *p.reference), 0.1);
  RemeshParameters params;
  params.max_passes = 0;  // the cleanup alone
  const RemeshResult out = testing::run_remesh(p, params);
  const TriMesh& m = out.mesh;
  EXPECT_GE(testing::min_alpha(m, *p.cs, *p.reference), 0.2);
  EXPECT_EQ(testing::boundary_loops(m), 1);
  EXPECT_EQ(testing::euler_characteristic(m), 1);
  // The four plate corners stay corners, in place; every vertex stays in the plane and in the
  // square, and boundary vertices stay on the square's sides.
  std::size_t corners = 0;
  for (auto v : m.vertices()) {
    const auto q = m.point(v);
    EXPECT_EQ(q[2], 0.0);
    EXPECT_GE(q[0], -1e-12);
    EXPECT_LE(q[0], 1 + 1e-12);
    EXPECT_GE(q[1], -1e-12);
    EXPECT_LE(q[1], 1 + 1e-12);
    if (out.vertex_flags[v.idx()] & kVertexCorner) {
      ++corners;
      EXPECT_TRUE((q[0] == 0 || q[0] == 1) && (q[1] == 0 || q[1] == 1)) << q;
    }
    if (m.is_boundary(v)) {
      const double side =
          std::min({std::abs(q[0]), std::abs(q[1]), std::abs(q[0] - 1), std::abs(q[1] - 1)});
      EXPECT_LE(side, 1e-12) << q;
    }
  }
  EXPECT_EQ(corners, 4u);
}

// plate_holes.STL listed in an order without locality is prepared in Z-order, and its field
// (INT in scrambled order) leaves a strip of needles between corners of two hole rims at the
// defaults: every midpoint split there makes another needle, and α min was 0.0013 before the
// cleanup split such a strip's interior edges at the centroid of their two triangles.
TEST(RemeshCleanup, ANeedleStripBetweenCornersIsMended) {
  const PolygonSoup plate = read_mesh_file(testing::data_path("plate_holes.STL"));
  const PipelineOutput out = run_remesh_pipeline(testing::shuffled(plate, 1), PipelineParameters{});
  EXPECT_TRUE(out.input.spatially_reordered);
  EXPECT_GE(out.outcome.quality.alpha_min, 0.2);
  EXPECT_EQ(out.outcome.quality.inverted_triangles, 0u);
  EXPECT_EQ(out.outcome.quality.corners_kept, out.outcome.quality.corners_input);
}

}  // namespace
}  // namespace acsmesh
