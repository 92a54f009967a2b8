// Change stamps: a failed test is skipped only while nothing it reads has changed since.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "remesh/change_stamps.hpp"

namespace acsmesh {
namespace {

using remesh_ops::ChangeStamps;

// Stamps with their failure records, as the flips and the smoothing use them.
struct RecordingStamps : ChangeStamps {
  explicit RecordingStamps(TriMesh& mesh,
                           std::uint32_t last_clock = std::numeric_limits<std::uint32_t>::max())
      : ChangeStamps(mesh, last_clock) {
    record_failures();
  }
};

// Two triangles a-b-c and b-a-d sharing the edge a-b, plus a vertex e off to the side of c.
struct TwoTriangles {
  TriMesh mesh;
  OpenMesh::VertexHandle a, b, c, d, e;
  OpenMesh::EdgeHandle shared;
  TwoTriangles() {
    a = mesh.add_vertex({0, 0, 0});
    b = mesh.add_vertex({1, 0, 0});
    c = mesh.add_vertex({0.5, 1, 0});
    d = mesh.add_vertex({0.5, -1, 0});
    e = mesh.add_vertex({1.5, 1, 0});
    mesh.add_face(a, b, c);
    mesh.add_face(b, a, d);
    mesh.add_face(b, e, c);
    shared = mesh.edge_handle(mesh.find_halfedge(a, b));
  }
};

// Failure records come only when asked for (the flips and the smoothing ask, on the compacted
// mesh): before that, nothing is settled and the mesh holds one stamp property, not three.
TEST(ChangeStamps, NothingIsSettledBeforeItFailed) {
  TwoTriangles t;
  const std::size_t vertex_properties = t.mesh.n_vprops(), edge_properties = t.mesh.n_eprops();
  ChangeStamps stamps(t.mesh);
  EXPECT_EQ(t.mesh.n_vprops(), vertex_properties + 1);
  EXPECT_EQ(t.mesh.n_eprops(), edge_properties);
  EXPECT_FALSE(stamps.recording_failures());
  EXPECT_FALSE(stamps.vertex_settled(t.a));
  EXPECT_FALSE(stamps.edge_settled(t.shared));
  stamps.record_failures();
  stamps.record_failures();  // once only
  EXPECT_EQ(t.mesh.n_vprops(), vertex_properties + 2);
  EXPECT_EQ(t.mesh.n_eprops(), edge_properties + 1);
  EXPECT_FALSE(stamps.vertex_settled(t.a));
  EXPECT_FALSE(stamps.edge_settled(t.shared));
  stamps.vertex_failed(t.a);
  stamps.edge_failed(t.shared);
  EXPECT_TRUE(stamps.vertex_settled(t.a));
  EXPECT_TRUE(stamps.edge_settled(t.shared));
  stamps.remove_properties();
  EXPECT_FALSE(stamps.recording_failures());
}

TEST(ChangeStamps, AFailureStaysSettledUntilSomethingItReadsChanges) {
  TwoTriangles t;
  RecordingStamps stamps(t.mesh);
  stamps.vertex_failed(t.a);
  stamps.edge_failed(t.shared);
  EXPECT_TRUE(stamps.vertex_settled(t.a));
  EXPECT_TRUE(stamps.edge_settled(t.shared));
  // e is neither a's neighbour nor a corner of the shared edge's triangles.
  stamps.tick();
  stamps.changed(t.e);
  EXPECT_TRUE(stamps.vertex_settled(t.a));
  EXPECT_TRUE(stamps.edge_settled(t.shared));
  // d is both: an opposite vertex of the edge and a neighbour of a.
  stamps.tick();
  stamps.changed(t.d);
  EXPECT_FALSE(stamps.vertex_settled(t.a));
  EXPECT_FALSE(stamps.edge_settled(t.shared));
  // Failing again after the change settles them again.
  stamps.vertex_failed(t.a);
  stamps.edge_failed(t.shared);
  EXPECT_TRUE(stamps.vertex_settled(t.a));
  EXPECT_TRUE(stamps.edge_settled(t.shared));
}

// When the clock runs out it starts again from 1: every failure recorded before must be
// forgotten, or a change stamped after the restart (with a smaller clock) would not unsettle
// it, and a test computed ahead before the restart must not count as still right.
TEST(ChangeStamps, TheClockRestartForgetsEveryFailureAndMoment) {
  TwoTriangles t;
  RecordingStamps stamps(t.mesh, /*last_clock=*/6);
  for (int i = 0; i < 4; ++i) stamps.tick();
  stamps.vertex_failed(t.a);  // at clock 5
  stamps.edge_failed(t.shared);
  const ChangeStamps::Moment before = stamps.now();
  EXPECT_TRUE(stamps.vertex_settled(t.a));
  EXPECT_TRUE(stamps.edge_unchanged_since(t.shared, before));
  stamps.tick();  // 6, the last
  EXPECT_TRUE(stamps.vertex_settled(t.a));
  stamps.tick();  // restarts, then 2
  EXPECT_FALSE(stamps.vertex_settled(t.a));
  EXPECT_FALSE(stamps.edge_settled(t.shared));
  EXPECT_FALSE(stamps.edge_unchanged_since(t.shared, before));
  // After the restart stamps work as before: fail, then a neighbour's change unsettles.
  stamps.vertex_failed(t.a);
  EXPECT_TRUE(stamps.vertex_settled(t.a));
  stamps.tick();
  stamps.changed(t.d);
  EXPECT_FALSE(stamps.vertex_settled(t.a));
}

TEST(ChangeStamps, AChangeStampedBeforeTheFailureDoesNotUnsettleIt) {
  TwoTriangles t;
  RecordingStamps stamps(t.mesh);
  stamps.tick();
  stamps.changed(t.b);
  stamps.vertex_failed(t.a);  // the test saw b's change
  EXPECT_TRUE(stamps.vertex_settled(t.a));
  stamps.tick();
  stamps.changed(t.a);  // its own change counts too
  EXPECT_FALSE(stamps.vertex_settled(t.a));
}

TEST(ChangeStamps, ARingChangeReachesTheNeighboursAndRetryForgets) {
  TwoTriangles t;
  RecordingStamps stamps(t.mesh);
  stamps.vertex_failed(t.a);
  stamps.edge_failed(t.shared);
  stamps.tick();
  stamps.changed_with_ring(t.e);                // stamps e, b and c, not a
  EXPECT_FALSE(stamps.vertex_settled(t.a));     // b and c are a's neighbours
  EXPECT_FALSE(stamps.edge_settled(t.shared));  // b is one of its ends
  stamps.vertex_failed(t.a);
  stamps.vertex_retry(t.a);
  EXPECT_FALSE(stamps.vertex_settled(t.a));
}

TEST(ChangeStamps, StampsFollowTheHandlesThroughGarbageCollection) {
  TwoTriangles t;
  t.mesh.request_vertex_status();
  t.mesh.request_edge_status();
  t.mesh.request_face_status();
  RecordingStamps stamps(t.mesh);
  stamps.vertex_failed(t.e);
  t.mesh.delete_vertex(t.a);  // takes d (left isolated) along
  t.mesh.garbage_collection();
  ASSERT_EQ(t.mesh.n_vertices(), 3u);
  // The collection renumbers the vertices left: e's failure moved with it, wherever it went.
  for (auto v : t.mesh.vertices()) {
    const bool is_e = t.mesh.point(v) == TriMesh::Point(1.5, 1, 0);
    EXPECT_EQ(stamps.vertex_settled(v), is_e) << v.idx();
  }
  stamps.remove_properties();
}

}  // namespace
}  // namespace acsmesh
