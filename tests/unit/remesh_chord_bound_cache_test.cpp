// The chord bound cache of smoothing (chord_bound_cache.hpp): bounds read back from either end
// of their edge, are forgotten when an end changes or the clock restarts, and the guard
// answers they skip keep every edge's guard points within the tolerance.

#include <gtest/gtest.h>

#include "remesh/chord_bound_cache.hpp"
#include "remesh_plate_run.hpp"

namespace acsmesh {
namespace {

using remesh_ops::ChangeStamps;
using remesh_ops::ChordBoundCache;

// Two triangles sharing edge 1-2.
TriMesh two_triangles() {
  TriMesh m;
  const auto a = m.add_vertex({0, 0, 0}), b = m.add_vertex({1, 0, 0});
  const auto c = m.add_vertex({0, 1, 0}), d = m.add_vertex({1, 1, 0});
  m.add_face(a, b, c);
  m.add_face(b, d, c);
  return m;
}

TEST(ChordBoundCache, BoundsReadBackFromEitherEndRoundedUp) {
  TriMesh m = two_triangles();
  ChangeStamps stamps(m);
  ChordBoundCache cache;
  cache.begin(m);
  ASSERT_TRUE(cache.active());
  const auto e =
      m.edge_handle(m.find_halfedge(OpenMesh::VertexHandle(1), OpenMesh::VertexHandle(2)));
  ChordBoundCache::Bounds b;
  EXPECT_FALSE(cache.lookup(m, stamps, e, OpenMesh::VertexHandle(1), b));  // nothing written
  cache.store(m, e, OpenMesh::VertexHandle(1), {0.1, 0.2, 0.3}, stamps.now());
  ASSERT_TRUE(cache.lookup(m, stamps, e, OpenMesh::VertexHandle(1), b));
  EXPECT_GE(b[0], 0.1);
  EXPECT_GE(b[1], 0.2);
  EXPECT_GE(b[2], 0.3);
  EXPECT_LT(b[2], 0.3 + 1e-7);
  ChordBoundCache::Bounds r;
  ASSERT_TRUE(cache.lookup(m, stamps, e, OpenMesh::VertexHandle(2), r));
  EXPECT_EQ(r[0], b[2]);
  EXPECT_EQ(r[1], b[1]);
  EXPECT_EQ(r[2], b[0]);
}

TEST(ChordBoundCache, ForgetsBoundsWhenAnEndChangesOrTheClockRestarts) {
  TriMesh m = two_triangles();
  ChangeStamps stamps(m, 5);  // restarts after clock 5
  ChordBoundCache cache;
  cache.begin(m);
  const OpenMesh::VertexHandle v1(1), v2(2), v0(0);
  const auto e = m.edge_handle(m.find_halfedge(v1, v2));
  ChordBoundCache::Bounds b;
  stamps.tick();
  stamps.changed(v1);
  cache.store(m, e, v1, {0.1, 0.1, 0.1}, stamps.now());
  stamps.tick();
  stamps.changed(v0);  // not an end of e
  EXPECT_TRUE(cache.lookup(m, stamps, e, v1, b));
  stamps.tick();
  stamps.changed(v2);
  EXPECT_FALSE(cache.lookup(m, stamps, e, v1, b));
  cache.store(m, e, v2, {0.1, 0.1, 0.1}, stamps.now());
  EXPECT_TRUE(cache.lookup(m, stamps, e, v1, b));
  for (int i = 0; i < 5; ++i) stamps.tick();  // past the restart: every stamp is 0 again
  EXPECT_FALSE(cache.lookup(m, stamps, e, v1, b));
}

TEST(ChordBoundCache, IsNotBegunOnAMeshOfMostlyDeletedEdges) {
  TriMesh m = two_triangles();
  m.request_vertex_status();
  m.request_edge_status();
  m.request_face_status();
  m.delete_face(OpenMesh::FaceHandle(1), true);  // 2 of 5 edges deleted: still begun
  ChordBoundCache cache;
  cache.begin(m);
  EXPECT_TRUE(cache.active());
  cache.end();
  EXPECT_FALSE(cache.active());
  m.delete_face(OpenMesh::FaceHandle(0), true);  // all deleted
  cache.begin(m);
  EXPECT_FALSE(cache.active());
}

// On the wavy plate, coarsened by a collapse sweep, three smoothing steps with the cache move
// about as many vertices as without it (709 both), and leave every guard point within the
// tolerance, which binds here: skipping by a bound that does not grow with the move ends 2×
// the tolerance away.
TEST(ChordBoundCache, SmoothingWithItKeepsEveryGuardPointWithinTheTolerance) {
  const double tolerance = 5e-4;
  std::size_t moves[2] = {0, 0};
  for (int cached = 0; cached < 2; ++cached) {
    testing::run_on_wavy_plate(2, tolerance, [&](remesh_ops::RemeshState& s) {
      remesh_ops::collapse_short_edges(s);
      s.compact();
      ChordBoundCache cache;
      if (cached) cache.begin(s.mesh);
      EXPECT_EQ(cache.active(), cached == 1);
      for (int k = 0; k < 3; ++k) moves[cached] += remesh_ops::smooth_vertices(s, &cache);
      EXPECT_LE(testing::max_guard_point_distance(s.mesh, s.ref), tolerance * (1 + 1e-9))
          << (cached ? "cached" : "walked");
      return std::size_t{0};
    });
  }
  ASSERT_GT(moves[0], 300u) << moves[1];
  EXPECT_NEAR(static_cast<double>(moves[1]), static_cast<double>(moves[0]), 0.05 * moves[0]);
}

}  // namespace
}  // namespace acsmesh
