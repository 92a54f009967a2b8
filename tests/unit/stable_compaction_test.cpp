// compact_stably: after collapses, the survivors keep their order, their properties and a
// consistent connectivity, and the mesh is the one garbage_collection() leaves, renumbered.

#include "mesh/stable_compaction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>
#include <stdexcept>
#include <vector>

#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

TriMesh tri_mesh(const PolygonSoup& soup) {
  TriMesh m;
  m.request_vertex_status();
  m.request_edge_status();
  m.request_face_status();
  for (const auto& p : soup.points) m.add_vertex({p.x(), p.y(), p.z()});
  for (std::size_t f = 0; f + 1 < soup.face_start.size(); ++f) {
    std::vector<OpenMesh::VertexHandle> face;
    for (auto c = soup.face_start[f]; c < soup.face_start[f + 1]; ++c) {
      face.emplace_back(static_cast<int>(soup.corners[c]));
    }
    m.add_face(face);
  }
  return m;
}

// Collapses every third edge whose collapse OpenMesh allows: a mesh with holes everywhere.
void collapse_some(TriMesh& m) {
  for (std::size_t i = 0; i < m.n_edges(); i += 3) {
    const OpenMesh::EdgeHandle e(static_cast<int>(i));
    if (m.status(e).deleted()) continue;
    const auto h = m.halfedge_handle(e, 0);
    if (m.is_collapse_ok(h)) m.collapse(h);
  }
}

// Each triangle as its corners' original ids, from the smallest on (the winding kept).
std::multiset<std::array<int, 3>> triangles(const TriMesh& m,
                                            OpenMesh::VPropHandleT<int> original) {
  std::multiset<std::array<int, 3>> out;
  for (auto f : m.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : m.fv_range(f)) t[k++] = m.property(original, v);
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.insert(t);
  }
  return out;
}

void expect_consistent(const TriMesh& m) {
  for (auto h : m.halfedges()) {
    ASSERT_EQ(m.next_halfedge_handle(m.prev_halfedge_handle(h)), h);
    ASSERT_EQ(m.from_vertex_handle(m.next_halfedge_handle(h)), m.to_vertex_handle(h));
    ASSERT_EQ(m.face_handle(m.next_halfedge_handle(h)), m.face_handle(h));
    ASSERT_FALSE(m.status(m.to_vertex_handle(h)).deleted());
  }
  for (auto f : m.faces()) ASSERT_EQ(m.face_handle(m.halfedge_handle(f)), f);
  for (auto v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    ASSERT_EQ(m.from_vertex_handle(m.halfedge_handle(v)), v);
  }
}

class StableCompaction : public ::testing::TestWithParam<int> {};

TEST_P(StableCompaction, KeepsTheSurvivorsInOrderWithTheirProperties) {
  // 0: a closed icosphere; 1: an open hemisphere, whose boundary halfedges have no face.
  const PolygonSoup soup =
      GetParam() == 0 ? testing::icosphere(1.0, 4) : testing::hemisphere(1.0, 48, 16);
  TriMesh m = tri_mesh(soup);
  OpenMesh::VPropHandleT<int> vertex_id;
  OpenMesh::EPropHandleT<int> edge_id;
  OpenMesh::FPropHandleT<int> face_id;
  OpenMesh::HPropHandleT<int> halfedge_id;
  m.add_property(vertex_id);
  m.add_property(edge_id);
  m.add_property(face_id);
  m.add_property(halfedge_id);
  for (auto v : m.vertices()) m.property(vertex_id, v) = v.idx();
  for (auto e : m.edges()) m.property(edge_id, e) = e.idx();
  for (auto f : m.faces()) m.property(face_id, f) = f.idx();
  for (auto h : m.halfedges()) m.property(halfedge_id, h) = h.idx();
  const std::vector<TriMesh::Point> points(m.points(), m.points() + m.n_vertices());
  collapse_some(m);
  TriMesh by_openmesh = m;
  by_openmesh.garbage_collection();
  std::size_t live_vertices = 0, live_edges = 0, live_faces = 0;
  for (auto v : m.all_vertices()) live_vertices += !m.status(v).deleted();
  for (auto e : m.all_edges()) live_edges += !m.status(e).deleted();
  for (auto f : m.all_faces()) live_faces += !m.status(f).deleted();
  ASSERT_LT(live_faces, m.n_faces() * 3 / 4);  // the collapses removed a good share

  compact_stably(m);
  EXPECT_EQ(m.n_vertices(), live_vertices);
  EXPECT_EQ(m.n_edges(), live_edges);
  EXPECT_EQ(m.n_faces(), live_faces);
  expect_consistent(m);
  // In their old order, each with its own point and ids (a halfedge keeps its side).
  for (std::size_t i = 1; i < m.n_vertices(); ++i) {
    const OpenMesh::VertexHandle a(static_cast<int>(i - 1)), b(static_cast<int>(i));
    EXPECT_LT(m.property(vertex_id, a), m.property(vertex_id, b));
  }
  for (auto v : m.vertices()) {
    EXPECT_EQ(m.point(v), points[static_cast<std::size_t>(m.property(vertex_id, v))]);
  }
  for (std::size_t i = 1; i < m.n_edges(); ++i) {
    EXPECT_LT(m.property(edge_id, OpenMesh::EdgeHandle(static_cast<int>(i - 1))),
              m.property(edge_id, OpenMesh::EdgeHandle(static_cast<int>(i))));
  }
  for (auto h : m.halfedges()) {
    EXPECT_EQ(m.property(halfedge_id, h), 2 * m.property(edge_id, m.edge_handle(h)) + h.idx() % 2);
  }
  for (std::size_t i = 1; i < m.n_faces(); ++i) {
    EXPECT_LT(m.property(face_id, OpenMesh::FaceHandle(static_cast<int>(i - 1))),
              m.property(face_id, OpenMesh::FaceHandle(static_cast<int>(i))));
  }
  // The same surface as OpenMesh's own compaction leaves.
  EXPECT_EQ(triangles(m, vertex_id), triangles(by_openmesh, vertex_id));
  std::size_t boundary = 0, boundary_by_openmesh = 0;
  for (auto h : m.halfedges()) boundary += m.is_boundary(h);
  for (auto h : by_openmesh.halfedges()) boundary_by_openmesh += by_openmesh.is_boundary(h);
  EXPECT_EQ(boundary, boundary_by_openmesh);
  if (GetParam() == 1) {
    EXPECT_GT(boundary, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(ClosedAndOpen, StableCompaction, ::testing::Values(0, 1));

TEST(StableCompactionInput, NeedsTheStatusOfEveryElement) {
  TriMesh m = tri_mesh(testing::icosphere(1.0, 1));
  // MeshTraits and tri_mesh() each request a status for every element kind: both released.
  m.release_edge_status();
  m.release_edge_status();
  ASSERT_FALSE(m.has_edge_status());
  EXPECT_THROW(compact_stably(m), std::logic_error);
}

TEST(StableCompactionInput, AMeshWithNothingDeletedIsUnchanged) {
  TriMesh m = tri_mesh(testing::icosphere(1.0, 2));
  const TriMesh before = m;
  compact_stably(m);
  ASSERT_EQ(m.n_vertices(), before.n_vertices());
  ASSERT_EQ(m.n_faces(), before.n_faces());
  for (auto h : m.halfedges()) {
    EXPECT_EQ(m.next_halfedge_handle(h), before.next_halfedge_handle(h));
    EXPECT_EQ(m.to_vertex_handle(h), before.to_vertex_handle(h));
  }
}

}  // namespace
}  // namespace acsmesh
