// Edge split: every edge longer than the split length in the metric (the boundary length for
// feature edges) is split at its midpoint moved onto the reference curve or surface, longest
// first (index order breaks ties, for determinism).

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

bool place_split_vertex(const RemeshState& s, OpenMesh::EdgeHandle e, Eigen::Vector3d& q,
                        VertexData& d) {
  const auto h = s.mesh.halfedge_handle(e, 0);
  const auto a = s.mesh.from_vertex_handle(h), b = s.mesh.to_vertex_handle(h);
  const Eigen::Vector3d mid = 0.5 * (s.pos(a) + s.pos(b));
  const VertexData &da = s.vd(a), &db = s.vd(b);
  if (s.is_feature(e)) {
    const std::uint32_t curve = s.ed(e).curve;
    if (curve == kNoCurve) return false;
    const std::uint32_t hint = da.curve == curve   ? da.segment
                               : db.curve == curve ? db.segment
                                                   : kNoSegment;
    const CurveProjection c = s.ref.project_to_curve(curve, mid, hint);
    q = c.point;
    Eigen::Vector3d n = da.unit_normal() + db.unit_normal();
    n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : da.unit_normal();
    d = s.make_vertex_data(q, n, c.triangle != kNoTriangle ? c.triangle : da.triangle, curve,
                           c.segment);
  } else {
    const SurfaceProjection sp = s.ref.project_to_surface(mid, da.triangle);
    q = sp.point;
    d = s.make_vertex_data(q, sp.normal, sp.triangle, kNoCurve, kNoSegment);
  }
  return q.allFinite();
}

bool split_keeps_validity(const RemeshState& s, OpenMesh::EdgeHandle e, const Eigen::Vector3d& q,
                          const VertexData& dq, double* worst_alpha, SplitChordGuard guard) {
  const TriMesh& m = s.mesh;
  if (worst_alpha) *worst_alpha = 2.0;
  const auto h0 = m.halfedge_handle(e, 0);
  // q replaces the edge's midpoint: each new chord q-x replaces the surface's chord mid-x.
  const Eigen::Vector3d mid =
      0.5 * (s.pos(m.from_vertex_handle(h0)) + s.pos(m.to_vertex_handle(h0)));
  auto chord_ok = [&](const Eigen::Vector3d& x) {
    return s.chord_near_input(q, x, dq.triangle) ||
           (guard == SplitChordGuard::kNoFartherThanReplaced &&
            s.chord_no_farther_than_replaced(q, mid, x, dq.triangle));
  };
  // The triangles the split makes must stay valid against the reference and near the input:
  // q lies on the surface, off the edge, so the two halves are new chords too.
  bool ok = s.near_input(q, dq.triangle) && chord_ok(s.pos(m.from_vertex_handle(h0))) &&
            chord_ok(s.pos(m.to_vertex_handle(h0)));
  for (int side = 0; side < 2 && ok; ++side) {
    const auto h = m.halfedge_handle(e, side);
    if (m.is_boundary(h)) continue;
    const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
    double qa, qb;
    ok = s.triangle_ok(s.pos(a), q, s.pos(c), s.vd(a), dq, s.vd(c), qa) &&
         s.triangle_ok(q, s.pos(b), s.pos(c), dq, s.vd(b), s.vd(c), qb) && chord_ok(s.pos(c));
    if (ok && worst_alpha) *worst_alpha = std::min({*worst_alpha, qa, qb});
    // A split may not create a sliver worse than both the floor and the face it splits.
    if (ok && std::min(qa, qb) < s.p.min_quality) {
      ok = std::min(qa, qb) >= s.face_alpha(m.face_handle(h));
    }
  }
  return ok;
}

void split_edge(RemeshState& s, OpenMesh::EdgeHandle e, const Eigen::Vector3d& q,
                const VertexData& dq) {
  TriMesh& m = s.mesh;
  const EdgeData ed = s.ed(e);
  const auto h0 = m.halfedge_handle(e, 0);
  const auto a = m.from_vertex_handle(h0), b = m.to_vertex_handle(h0);
  const auto v = m.add_vertex(TriMesh::Point(q.x(), q.y(), q.z()));
  s.vd(v) = dq;
  s.stamps.tick();
  m.split(e, v);
  s.stamps.changed_with_ring(v);
  for (auto out : m.voh_range(v)) {
    const auto w = m.to_vertex_handle(out);
    s.ed(m.edge_handle(out)) = (w == a || w == b) ? ed : EdgeData{};
  }
}

std::size_t split_long_edges(RemeshState& s) {
  TriMesh& m = s.mesh;
  auto threshold = [&](OpenMesh::EdgeHandle e) {
    return s.is_feature(e) ? s.p.split_length_boundary : s.p.split_length;
  };
  std::vector<std::pair<double, int>> queue;
  for (auto e : m.edges()) {
    if (m.status(e).deleted()) continue;
    const double l = s.edge_length(e);
    if (l > threshold(e)) queue.emplace_back(l, e.idx());
  }
  // Every queued split may add a vertex: refuse before growing past the cap.
  if (s.p.max_vertices > 0 && m.n_vertices() + queue.size() > s.p.max_vertices) {
    throw InputError(InputError::Kind::kTooLarge, "remesh", "max_vertices",
                     "the metric asks for more than " + std::to_string(s.p.max_vertices) +
                         " vertices (" + std::to_string(m.n_vertices()) + " now, " +
                         std::to_string(queue.size()) +
                         " edges to split): sizes too small for the mesh");
  }
  std::sort(queue.begin(), queue.end(), [](const auto& x, const auto& y) {
    return x.first != y.first ? x.first > y.first : x.second < y.second;
  });
  std::size_t splits = 0;
  for (const auto& [length, index] : queue) {
    const OpenMesh::EdgeHandle e(index);
    if (m.status(e).deleted() || s.edge_length(e) <= threshold(e)) continue;
    Eigen::Vector3d q;
    VertexData dq;
    if (!place_split_vertex(s, e, q, dq)) continue;
    if (!split_keeps_validity(s, e, q, dq)) continue;
    split_edge(s, e, q, dq);
    ++splits;
  }
  return splits;
}

}  // namespace acsmesh::remesh_ops
