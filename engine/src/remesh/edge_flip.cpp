// Edge flip: an interior non-feature edge is flipped when the worst metric quality α of its
// two triangles rises, or when the valences of its four vertices get closer to the regular
// ones (6 inside, 4 on a boundary) without a real loss of α — the α rule alone cannot leave a
// symmetric local optimum such as a grid of right triangles, the valence rule does
// (Botsch–Kobbelt). The new triangles must stay valid against the reference. Sweeps go in edge
// index order, for determinism.

#include <algorithm>
#include <cstdlib>

#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

namespace {

constexpr double kMinGain = 1e-3;  // α must rise by this much: no flip-flopping on ties
constexpr int kMaxSweeps = 3;
constexpr double kValenceFlipKeep = 0.8;  // a valence flip keeps at least this share of α
constexpr double kGoodPair = 0.9;         // α above which the α rule alone cannot gain much

// Distance of a vertex's valence from the regular one (corners are not counted).
int valence_excess(const RemeshState& s, OpenMesh::VertexHandle v, int change) {
  if (s.vd(v).corner) return 0;
  const int target = s.mesh.is_boundary(v) ? 4 : 6;
  return std::abs(static_cast<int>(s.mesh.valence(v)) + change - target);
}

}  // namespace

std::size_t flip_edges(RemeshState& s) {
  TriMesh& m = s.mesh;
  std::size_t flips = 0;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    std::size_t this_sweep = 0;
    for (auto e : m.edges()) {
      if (m.status(e).deleted() || s.is_feature(e) || m.is_boundary(e)) continue;
      const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
      const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
      const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
      const auto d = m.to_vertex_handle(m.next_halfedge_handle(o));
      const int now = valence_excess(s, a, 0) + valence_excess(s, b, 0) + valence_excess(s, c, 0) +
                      valence_excess(s, d, 0);
      const int then = valence_excess(s, a, -1) + valence_excess(s, b, -1) +
                       valence_excess(s, c, 1) + valence_excess(s, d, 1);
      const double before =
          std::min(s.face_alpha(m.face_handle(h)), s.face_alpha(m.face_handle(o)));
      // Good pairs are left alone unless the valences improve (saves most evaluations).
      if (before > kGoodPair && then >= now) continue;
      const Eigen::Vector3d pa = s.pos(a), pb = s.pos(b), pc = s.pos(c), pd = s.pos(d);
      double q1, q2;
      if (!s.triangle_ok(pa, pd, pc, s.vd(a), s.vd(d), s.vd(c), q1) ||
          !s.triangle_ok(pd, pb, pc, s.vd(d), s.vd(b), s.vd(c), q2)) {
        continue;
      }
      const double after = std::min(q1, q2);
      const bool better =
          after >= before + kMinGain ||
          (then < now && after >= kValenceFlipKeep * before && after >= s.p.min_quality);
      if (!better) continue;
      if (after < s.p.min_quality && after <= before) continue;
      if (!m.is_flip_ok(e)) continue;
      if (!s.near_input(0.5 * (pc + pd), s.vd(c).triangle)) continue;
      m.flip(e);
      ++this_sweep;
    }
    flips += this_sweep;
    if (this_sweep == 0) break;
  }
  return flips;
}

}  // namespace acsmesh::remesh_ops
