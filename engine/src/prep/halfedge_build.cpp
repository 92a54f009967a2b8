// Halfedge construction that can hold ANY input. Edges with ≠ 2 faces and orientation cuts are
// cut: each face keeps its own copy of such an edge with a boundary halfedge opposite. Each
// point then becomes one mesh vertex per fan of corners connected through uncut edges, so
// every vertex is a disk or half-disk and the structure is valid by construction.
//
// The connectivity is written straight into OpenMesh's arrays instead of through add_face:
// the fans and edge pairs are already known, so add_face's searches and its failure modes
// ("complex edge", "patch re-linking failed") would only cost time.

#include <cassert>

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {

void build_halfedge_mesh(const FlatMesh& flat, EdgeTable table,
                         std::vector<std::uint8_t> orientation_cut, PreparedMesh& out) {
  const std::size_t nc = flat.corners.size();
  const std::size_t nf = flat.num_faces();
  const std::size_t np = flat.points.size();

  // Pair the two halfedges of every uncut manifold edge.
  std::vector<std::uint32_t> mate(nc, kNone);
  for (std::size_t e = 0; e < table.num_edges(); ++e) {
    const std::uint32_t cnt = table.count(e);
    if (cnt > 2) ++out.report.non_manifold_edges;
    if (cnt != 2 || orientation_cut[e]) continue;
    const std::uint32_t c = table.edge_corners[table.edge_start[e]];
    const std::uint32_t d = table.edge_corners[table.edge_start[e] + 1];
    // orient_faces guarantees opposite directions; anything else stays cut.
    if (flat.corners[c] == flat.corners[flat.next(d)]) {
      mate[c] = d;
      mate[d] = c;
    }
  }
  // The corners along edges with > 2 faces: all the table is read for from here on.
  std::vector<bool> on_non_manifold_edge(nc, false);
  for (std::size_t e = 0; e < table.num_edges(); ++e) {
    if (table.count(e) <= 2) continue;
    for (std::uint32_t k = table.edge_start[e]; k < table.edge_start[e + 1]; ++k) {
      on_non_manifold_edge[table.edge_corners[k]] = true;
    }
  }
  table = EdgeTable();
  std::vector<std::uint8_t>().swap(orientation_cut);

  // One vertex per fan: rotate around a corner's point via next(mate(c)), back via
  // mate(prev(c)). The first fan of a point keeps the point's index.
  std::vector<std::uint32_t> vid(nc, kNone);
  std::vector<std::uint8_t> taken(np, 0);
  std::vector<std::uint32_t> extra_point;
  for (std::uint32_t c0 = 0; c0 < nc; ++c0) {
    if (vid[c0] != kNone) continue;
    const std::uint32_t p = flat.corners[c0];
    std::uint32_t id = p;
    if (taken[p]) {
      id = static_cast<std::uint32_t>(np + extra_point.size());
      extra_point.push_back(p);
    }
    taken[p] = 1;
    // Forward from c0; only a fan that is not closed also needs the walk backwards.
    std::uint32_t x = c0;
    do {
      vid[x] = id;
      x = mate[x] == kNone ? kNone : flat.next(mate[x]);
    } while (x != kNone && x != c0);
    if (x == kNone) {
      for (std::uint32_t y = mate[flat.prev(c0)]; y != kNone; y = mate[flat.prev(y)]) vid[y] = id;
    }
  }
  out.report.non_manifold_vertices_split = extra_point.size();

  std::size_t ne = 0;
  for (std::uint32_t c = 0; c < nc; ++c) ne += (mate[c] == kNone || c < mate[c]) ? 1 : 0;
  const std::size_t nv = np + extra_point.size();

  PolyMesh& mesh = out.mesh;
  mesh.clear();
  mesh.resize(nv, ne, nf);
  out.vertex_origin.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t p = v < np ? static_cast<std::uint32_t>(v) : extra_point[v - np];
    const Eigen::Vector3d& x = flat.points[p];
    mesh.set_point(OpenMesh::VertexHandle(static_cast<int>(v)),
                   OpenMesh::Vec3d(x.x(), x.y(), x.z()));
    out.vertex_origin[v] = flat.point_origin[p];
  }

  // Edges: h0 = 2e runs along corner c, h1 = 2e+1 along its mate or is a boundary halfedge.
  std::vector<int> he(nc);
  out.edge_flags.assign(ne, 0);
  int e = 0;
  for (std::uint32_t c = 0; c < nc; ++c) {
    if (mate[c] != kNone && mate[c] < c) continue;
    const OpenMesh::HalfedgeHandle h0(2 * e), h1(2 * e + 1);
    mesh.set_vertex_handle(h0, OpenMesh::VertexHandle(static_cast<int>(vid[flat.next(c)])));
    mesh.set_vertex_handle(h1, OpenMesh::VertexHandle(static_cast<int>(vid[c])));
    he[c] = h0.idx();
    if (mate[c] != kNone) {
      he[mate[c]] = h1.idx();
    } else {
      out.edge_flags[e] = kEdgeBoundary;
      if (on_non_manifold_edge[c]) out.edge_flags[e] |= kEdgeNonManifold;
    }
    ++e;
  }
  for (std::uint32_t f = 0; f < nf; ++f) {
    const OpenMesh::FaceHandle fh(static_cast<int>(f));
    mesh.set_halfedge_handle(fh, OpenMesh::HalfedgeHandle(he[flat.face_start[f]]));
    for (std::uint32_t c = flat.face_start[f]; c < flat.face_start[f + 1]; ++c) {
      const OpenMesh::HalfedgeHandle h(he[c]);
      mesh.set_face_handle(h, fh);
      mesh.set_next_halfedge_handle(h, OpenMesh::HalfedgeHandle(he[flat.next(c)]));
      mesh.set_halfedge_handle(OpenMesh::VertexHandle(static_cast<int>(vid[c])), h);
    }
  }
  // A boundary vertex must point at its (unique) outgoing boundary halfedge; boundary halfedges
  // then chain through it.
  for (std::uint32_t c = 0; c < nc; ++c) {
    if (mate[c] != kNone) continue;
    const OpenMesh::HalfedgeHandle b(he[c] ^ 1);
    mesh.set_halfedge_handle(OpenMesh::VertexHandle(static_cast<int>(vid[flat.next(c)])), b);
  }
  for (std::uint32_t c = 0; c < nc; ++c) {
    if (mate[c] != kNone) continue;
    const OpenMesh::HalfedgeHandle b(he[c] ^ 1);
    const OpenMesh::HalfedgeHandle n =
        mesh.halfedge_handle(OpenMesh::VertexHandle(static_cast<int>(vid[c])));
    assert(mesh.is_boundary(n));
    mesh.set_next_halfedge_handle(b, n);
  }
}

}  // namespace acsmesh::prep
