#include "remesh/collapse_link_condition.hpp"

#include <algorithm>
#include <array>

namespace acsmesh::remesh_ops {

namespace {

// Of the triangle on halfedge h (not a boundary halfedge): its third vertex, and whether both
// of its other edges lie on the boundary (then the collapse would leave a dangling edge).
OpenMesh::VertexHandle apex(const TriMesh& m, OpenMesh::HalfedgeHandle h, bool& both_boundary) {
  const auto h1 = m.next_halfedge_handle(h);
  const auto h2 = m.next_halfedge_handle(h1);
  both_boundary = m.is_boundary(m.opposite_halfedge_handle(h1)) &&
                  m.is_boundary(m.opposite_halfedge_handle(h2));
  return m.to_vertex_handle(h1);
}

}  // namespace

bool collapse_keeps_manifold(const TriMesh& m, OpenMesh::HalfedgeHandle v0v1) {
  if (m.status(m.edge_handle(v0v1)).deleted()) return false;
  const auto v1v0 = m.opposite_halfedge_handle(v0v1);
  const auto v0 = m.to_vertex_handle(v1v0);
  const auto v1 = m.to_vertex_handle(v0v1);
  if (m.status(v0).deleted() || m.status(v1).deleted()) return false;
  const bool left_face = !m.is_boundary(v0v1), right_face = !m.is_boundary(v1v0);
  OpenMesh::VertexHandle vl, vr;  // invalid where the edge has no face
  bool dangling = false;
  if (left_face) {
    vl = apex(m, v0v1, dangling);
    if (dangling) return false;
  }
  if (right_face) {
    vr = apex(m, v1v0, dangling);
    if (dangling) return false;
  }
  if (vl == vr) return false;  // one triangle folded onto the other, or no face at all
  // An interior edge between two boundary vertices would pinch the surface.
  if (m.is_boundary(v0) && m.is_boundary(v1) && left_face && right_face) return false;
  // The rings of v0 and v1 may share only the apexes of the edge's own triangles.
  constexpr std::size_t kSmallRing = 32;
  std::array<int, kSmallRing> ring1{};
  std::size_t n1 = 0;
  bool small = true;
  for (auto w : m.vv_range(v1)) {
    if (n1 == kSmallRing) {
      small = false;
      break;
    }
    ring1[n1++] = w.idx();
  }
  auto in_ring1 = [&](OpenMesh::VertexHandle w) {
    if (small) return std::find(ring1.begin(), ring1.begin() + n1, w.idx()) != ring1.begin() + n1;
    for (auto u : m.vv_range(v1)) {
      if (u == w) return true;
    }
    return false;
  };
  for (auto w : m.vv_range(v0)) {
    if ((left_face && w == vl) || (right_face && w == vr)) continue;
    if (in_ring1(w)) return false;
  }
  return true;
}

}  // namespace acsmesh::remesh_ops
