#include "acsmesh/feature_chain.hpp"

#include <algorithm>

namespace acsmesh {

namespace {

// The feature halfedge leaving v other than along `came_from`, or invalid when v is a corner,
// an end, or a branching point.
OpenMesh::HalfedgeHandle next_feature(const PreparedMesh& prepared, OpenMesh::VertexHandle v,
                                      OpenMesh::EdgeHandle came_from) {
  if (prepared.is_corner(v)) return OpenMesh::HalfedgeHandle();
  const PolyMesh& mesh = prepared.mesh;
  OpenMesh::HalfedgeHandle found;
  int count = 0;
  for (auto h : mesh.voh_range(v)) {
    OpenMesh::EdgeHandle e = mesh.edge_handle(h);
    if (e == came_from || !prepared.is_feature_edge(e)) continue;
    found = h;
    ++count;
  }
  return count == 1 ? found : OpenMesh::HalfedgeHandle();
}

// Walks from `start` away along feature edges, appending the vertices reached.
void walk(const PreparedMesh& prepared, OpenMesh::VertexHandle start, OpenMesh::EdgeHandle edge,
          int steps, OpenMesh::VertexHandle stop_at, std::vector<OpenMesh::VertexHandle>& out) {
  const PolyMesh& mesh = prepared.mesh;
  OpenMesh::VertexHandle v = start;
  OpenMesh::EdgeHandle came_from = edge;
  for (int k = 0; k < steps; ++k) {
    OpenMesh::HalfedgeHandle h = next_feature(prepared, v, came_from);
    if (!h.is_valid()) return;
    OpenMesh::VertexHandle w = mesh.to_vertex_handle(h);
    if (w == stop_at || std::find(out.begin(), out.end(), w) != out.end()) return;  // closed loop
    out.push_back(w);
    v = w;
    came_from = mesh.edge_handle(h);
  }
}

}  // namespace

std::vector<OpenMesh::VertexHandle> feature_chain(const PreparedMesh& prepared,
                                                  OpenMesh::EdgeHandle edge, int edges_each_side) {
  const PolyMesh& mesh = prepared.mesh;
  OpenMesh::HalfedgeHandle h = mesh.halfedge_handle(edge, 0);
  OpenMesh::VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
  std::vector<OpenMesh::VertexHandle> backward, forward;
  walk(prepared, a, edge, edges_each_side, b, backward);
  walk(prepared, b, edge, edges_each_side, a, forward);
  // Drop vertices the two walks share (a short closed loop reached from both sides).
  for (auto v : forward) {
    auto it = std::find(backward.begin(), backward.end(), v);
    if (it != backward.end()) backward.erase(it, backward.end());
  }
  std::vector<OpenMesh::VertexHandle> chain(backward.rbegin(), backward.rend());
  chain.push_back(a);
  chain.push_back(b);
  chain.insert(chain.end(), forward.begin(), forward.end());
  return chain;
}

}  // namespace acsmesh
