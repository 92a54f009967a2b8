// The start mesh and the remesh's per-element data have room for the first sweep's splits
// (mesh/growth_room.hpp): the first split must not reallocate any of them. On bunny_loop2 it
// reallocated every array at once, the pipeline's memory peak (558 -> 628 MB).

#include <gtest/gtest.h>

#include "remesh/remesh_state.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

TEST(RemeshGrowthRoom, TheFirstSplitsReallocateNoArrayOfTheStartMesh) {
  const testing::RemeshPipeline p =
      testing::uniform_pipeline(testing::flat_grid_plate(40, 0.025), 0.1);
  // Triangulated here as the pipeline does (a copy, as in p.triangles, has no room).
  TriangulatedMesh start = triangulate_polygons(p.prepared);
  RemeshParameters params;
  remesh_ops::RemeshState s(start.mesh, *p.reference, *p.cs, params);
  remesh_ops::initialise_from_start(s, start);
  TriMesh& m = s.mesh;
  const void* points = m.points();
  // The remesh computes face normals for its output only.
  EXPECT_FALSE(m.has_face_normals());
  const void* vertex_data = m.property(s.vdata).data_vector().data();
  const void* edge_data = m.property(s.edata).data_vector().data();
  const std::size_t vertices = m.n_vertices();
  // A hundred splits, 2 % of the plate's 4 920 edges.
  std::size_t splits = 0;
  for (int i = 0; i < 400 && splits < 100; i += 4) {
    const OpenMesh::EdgeHandle e(i);
    Eigen::Vector3d q;
    remesh_ops::VertexData dq;
    if (!remesh_ops::place_split_vertex(s, e, q, dq)) continue;
    remesh_ops::split_edge(s, e, q, dq);
    ++splits;
  }
  ASSERT_EQ(splits, 100u);
  ASSERT_EQ(m.n_vertices(), vertices + 100);
  EXPECT_EQ(points, m.points());
  EXPECT_EQ(vertex_data, m.property(s.vdata).data_vector().data());
  EXPECT_EQ(edge_data, m.property(s.edata).data_vector().data());
}

}  // namespace
}  // namespace acsmesh
