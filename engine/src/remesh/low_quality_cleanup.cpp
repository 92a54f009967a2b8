// Low-quality cleanup, run once after the remeshing loop: the loop's operators leave a few
// triangles far below the α aim where their own rules block each other (a split would make a
// worse child, a collapse a new edge above the split length, a flip would cut a feature edge,
// smoothing keeps its quality floor). Each triangle below kCleanupTarget, worst first, tries in
// order a flip of one of its non-feature edges, a collapse of one of its edges, a move of one of
// its vertices and a split of its longest edge; the first operation that strictly raises the worst
// α of the triangles it touches and passes the loop's guards (validity against the reference,
// features, feature chords, Hausdorff) is kept. A collapse may leave an edge longer than the
// split length, up to the longest edge already at its ends (or kLongerEdge × the boundary split
// length): the long edges beside such slivers are why the loop's collapse refused them. Every
// new or moved edge must also stay within the feature chord tolerance of the input, since these
// edges can be longer than the loop's. Rounds repeat while something changes; the order is
// fixed (α, then face index), so the result does not depend on threads.

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <utility>
#include <vector>

#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

namespace {

constexpr double kLongerEdge = 2.0;  // a cleanup collapse may leave edges up to this × split length
constexpr double kMinGain = 1e-4;    // α must rise by this much (no cycling on ties)
constexpr int kMaxRounds = 8;
// Vertex moves: towards each candidate target by these shares (the full step may fold a face).
constexpr std::array<double, 5> kSteps = {1.0, 0.5, 0.25, 0.125, 0.0625};

using VH = OpenMesh::VertexHandle;
using FH = OpenMesh::FaceHandle;
using HH = OpenMesh::HalfedgeHandle;

// The worst α of the faces around the given vertices.
double fan_quality(const RemeshState& s, std::initializer_list<VH> vs) {
  double worst = 2.0;
  for (VH v : vs) {
    for (auto f : s.mesh.vf_range(v)) worst = std::min(worst, s.face_alpha(f));
  }
  return worst;
}

// Whether segment a-b stays within the Hausdorff tolerance of the input (at the guard's three
// points) or, without one, within the feature chord tolerance at its midpoint (the cleanup's
// own guard). With a Hausdorff tolerance the feature chord tolerance is that tolerance
// (RemeshState), whose midpoint test chord_near_input has made.
bool cleanup_chord_ok(const RemeshState& s, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      std::uint32_t hint) {
  if (s.p.hausdorff_tolerance > 0) return s.chord_near_input(a, b, hint);
  return !(s.feature_chord_tolerance > 0) ||
         s.ref.near_input(0.5 * (a + b), s.feature_chord_tolerance, hint);
}

bool try_flip(RemeshState& s, OpenMesh::EdgeHandle e) {
  TriMesh& m = s.mesh;
  if (s.is_feature(e) || m.is_boundary(e)) return false;
  const HH h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
  const VH a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
  const VH c = m.to_vertex_handle(m.next_halfedge_handle(h));
  const VH d = m.to_vertex_handle(m.next_halfedge_handle(o));
  const double before = std::min(s.face_alpha(m.face_handle(h)), s.face_alpha(m.face_handle(o)));
  const Eigen::Vector3d pa = s.pos(a), pb = s.pos(b), pc = s.pos(c), pd = s.pos(d);
  double q1, q2;
  if (!s.triangle_ok(pa, pd, pc, s.vd(a), s.vd(d), s.vd(c), q1) ||
      !s.triangle_ok(pd, pb, pc, s.vd(d), s.vd(b), s.vd(c), q2)) {
    return false;
  }
  if (std::min(q1, q2) < before + kMinGain || !m.is_flip_ok(e)) return false;
  if (!cleanup_chord_ok(s, pc, pd, s.vd(c).triangle)) return false;
  m.flip(e);
  return true;
}

// The longest metric edge at v.
double longest_edge(const RemeshState& s, VH v) {
  double longest = 0;
  for (auto e : s.mesh.ve_range(v)) longest = std::max(longest, s.edge_length(e));
  return longest;
}

// The worst α around to_vertex(h) after collapsing h, or −1 when a guard fails. A new edge may
// be longer than the split length, up to the longest edge at either end now: the loop's rule
// would keep a sliver whose neighbours are already long.
double collapse_result(RemeshState& s, HH h) {
  const TriMesh& m = s.mesh;
  if (!collapse_features_allow(s, h) || !collapse_topology_allows(s, h)) return -1.0;
  const VH v0 = m.from_vertex_handle(h), v1 = m.to_vertex_handle(h);
  const double limit = std::max(kLongerEdge * s.p.split_length_boundary,
                                std::max(longest_edge(s, v0), longest_edge(s, v1)));
  double worst = collapse_quality(s, h, limit / s.p.split_length);
  if (worst < 0) return -1.0;
  const Eigen::Vector3d p1 = s.pos(v1);
  for (auto w : m.vv_range(v0)) {
    if (w == v1) continue;
    if (RemeshState::metric_length(s.vd(v1).tinv, s.vd(w).tinv, p1, s.pos(w)) > limit) return -1.0;
    if (!cleanup_chord_ok(s, p1, s.pos(w), s.vd(v1).triangle)) return -1.0;
  }
  // v1's faces away from v0 stay as they are but still count in the fan.
  for (auto f : m.vf_range(v1)) {
    bool has_v0 = false;
    for (auto v : m.fv_range(f)) has_v0 |= v == v0;
    if (!has_v0) worst = std::min(worst, s.face_alpha(f));
  }
  return worst;
}

// The face's three edges by metric length, shortest or longest first (index order breaks ties).
std::array<OpenMesh::EdgeHandle, 3> edges_by_length(const RemeshState& s, FH f,
                                                    bool longest_first) {
  std::array<std::pair<double, int>, 3> keyed;
  int k = 0;
  for (auto h : s.mesh.fh_range(f)) {
    const auto e = s.mesh.edge_handle(h);
    keyed[k++] = {longest_first ? -s.edge_length(e) : s.edge_length(e), e.idx()};
  }
  std::sort(keyed.begin(), keyed.end());
  std::array<OpenMesh::EdgeHandle, 3> edges;
  for (int i = 0; i < 3; ++i) edges[i] = OpenMesh::EdgeHandle(keyed[i].second);
  return edges;
}

bool try_collapse(RemeshState& s, FH f) {
  TriMesh& m = s.mesh;
  for (const OpenMesh::EdgeHandle e : edges_by_length(s, f, /*longest_first=*/false)) {
    const HH h0 = m.halfedge_handle(e, 0);
    const double before = fan_quality(s, {m.from_vertex_handle(h0), m.to_vertex_handle(h0)});
    HH chosen;
    double best = before + kMinGain;
    for (int side = 0; side < 2; ++side) {
      const HH h = m.halfedge_handle(e, side);
      const double q = collapse_result(s, h);
      if (q >= best) {
        best = q;
        chosen = h;
      }
    }
    if (chosen.is_valid()) {
      collapse_edge(s, chosen);
      return true;
    }
  }
  return false;
}

// Splits edge e at q when the worst α of the faces on both sides rises (a cap over a long
// feature edge, which no flip may cut).
bool split_if_better(RemeshState& s, OpenMesh::EdgeHandle e, const Eigen::Vector3d& q,
                     const VertexData& dq) {
  TriMesh& m = s.mesh;
  if (!s.near_input(q, dq.triangle)) return false;
  // q lies off the edge, on the surface: the chords to the edge's ends are new too.
  const HH h0 = m.halfedge_handle(e, 0);
  if (!cleanup_chord_ok(s, q, s.pos(m.from_vertex_handle(h0)), dq.triangle) ||
      !cleanup_chord_ok(s, q, s.pos(m.to_vertex_handle(h0)), dq.triangle)) {
    return false;
  }
  double before = 2.0, after = 2.0;
  for (int side = 0; side < 2; ++side) {
    const HH h = m.halfedge_handle(e, side);
    if (m.is_boundary(h)) continue;
    before = std::min(before, s.face_alpha(m.face_handle(h)));
    const VH a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const VH c = m.to_vertex_handle(m.next_halfedge_handle(h));
    double qa, qb;
    if (!s.triangle_ok(s.pos(a), q, s.pos(c), s.vd(a), dq, s.vd(c), qa) ||
        !s.triangle_ok(q, s.pos(b), s.pos(c), dq, s.vd(b), s.vd(c), qb) ||
        !cleanup_chord_ok(s, q, s.pos(c), dq.triangle)) {
      return false;
    }
    after = std::min({after, qa, qb});
  }
  if (after < before + kMinGain) return false;
  split_edge(s, e, q, dq);
  return true;
}

// Splits the face's longest edge at its midpoint when that raises the worst α. Else splits one
// of its interior edges, longest first, at the centroid of the edge's two triangles' corners:
// a needle strip between corners (which neither move nor go), where every midpoint split makes
// another needle, gets a vertex off the strip's line.
bool try_split(RemeshState& s, FH f) {
  TriMesh& m = s.mesh;
  OpenMesh::EdgeHandle e;
  double longest = 0;
  for (auto h : m.fh_range(f)) {
    const double l = s.edge_length(m.edge_handle(h));
    if (l > longest) {
      longest = l;
      e = m.edge_handle(h);
    }
  }
  if (!e.is_valid() || longest < 2 * s.p.collapse_length) return false;
  Eigen::Vector3d q;
  VertexData dq;
  if (place_split_vertex(s, e, q, dq) && split_if_better(s, e, q, dq)) return true;
  for (const OpenMesh::EdgeHandle g : edges_by_length(s, f, /*longest_first=*/true)) {
    if (s.is_feature(g) || m.is_boundary(g) || s.edge_length(g) < 2 * s.p.collapse_length) {
      continue;
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int side = 0; side < 2; ++side) {
      const HH h = m.halfedge_handle(g, side);
      centroid +=
          s.pos(m.from_vertex_handle(h)) + s.pos(m.to_vertex_handle(m.next_halfedge_handle(h)));
    }
    centroid /= 4.0;
    const HH h0 = m.halfedge_handle(g, 0);
    const SurfaceProjection sp =
        s.ref.project_to_surface(centroid, s.vd(m.from_vertex_handle(h0)).triangle);
    if (!sp.point.allFinite()) continue;
    const VertexData dc =
        s.make_vertex_data(sp.point, sp.normal, sp.triangle, kNoCurve, kNoSegment);
    if (split_if_better(s, g, sp.point, dc)) return true;
  }
  return false;
}

// The worst α of v's faces with v at q, or −1 when a guard fails.
double move_result(const RemeshState& s, VH v, const Eigen::Vector3d& q, const VertexData& dq) {
  const TriMesh& m = s.mesh;
  if (!s.near_input(q, dq.triangle)) return -1.0;
  double worst = 2.0;
  const auto track = [&](OpenMesh::FaceHandle, double a) { worst = std::min(worst, a); };
  if (!for_each_moved_face(s, v, q, dq, track)) return -1.0;
  for (auto h : m.voh_range(v)) {
    const EdgeData& ed = s.ed(m.edge_handle(h));
    const VH w = m.to_vertex_handle(h);
    if (!cleanup_chord_ok(s, q, s.pos(w), dq.triangle)) return -1.0;
    if (ed.flags != 0 && !s.feature_chord_ok(ed.curve, q, dq, s.pos(w), s.vd(w))) return -1.0;
  }
  return worst;
}

// Candidate targets for vertex v of the bad face f: the centroid of its neighbours (its curve
// neighbours for a curve vertex) and the apex of the equilateral triangle over f's opposite
// edge, on v's side (lifts a cap off the edge it lies on).
std::vector<Eigen::Vector3d> move_targets(const RemeshState& s, FH f, VH v) {
  const TriMesh& m = s.mesh;
  const VertexData& d = s.vd(v);
  std::vector<Eigen::Vector3d> targets;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto h : m.voh_range(v)) {
    const EdgeData& ed = s.ed(m.edge_handle(h));
    if (d.curve != kNoCurve && (ed.flags == 0 || ed.curve != d.curve)) continue;
    sum += s.pos(m.to_vertex_handle(h));
    ++n;
  }
  if (n > 0) targets.push_back(sum / n);
  HH opposite;
  for (auto h : m.fh_range(f)) {
    if (m.from_vertex_handle(h) != v && m.to_vertex_handle(h) != v) opposite = h;
  }
  const Eigen::Vector3d a = s.pos(m.from_vertex_handle(opposite));
  const Eigen::Vector3d b = s.pos(m.to_vertex_handle(opposite));
  const Eigen::Vector3d mid = 0.5 * (a + b);
  Eigen::Vector3d side = d.unit_normal().cross(b - a);  // in the tangent plane, away from a-b
  if (side.dot(s.pos(v) - mid) < 0) side = -side;
  if (side.norm() > 0)
    targets.push_back(mid + std::sqrt(3.0) / 2 * side.normalized() * (b - a).norm());
  return targets;
}

bool try_move(RemeshState& s, FH f) {
  TriMesh& m = s.mesh;
  std::array<VH, 3> vs;
  int k = 0;
  for (auto v : m.fv_range(f)) vs[k++] = v;
  for (VH v : vs) {
    if (s.vd(v).corner) continue;
    const double before = fan_quality(s, {v});
    double best = before + kMinGain;
    Eigen::Vector3d best_q;
    VertexData best_d;
    const Eigen::Vector3d p = s.pos(v);
    for (const Eigen::Vector3d& target : move_targets(s, f, v)) {
      for (double step : kSteps) {
        Eigen::Vector3d q;
        VertexData dq;
        if (!place_moved_vertex(s, v, p + step * (target - p), q, dq)) continue;
        const double a = move_result(s, v, q, dq);
        if (a >= best) {
          best = a;
          best_q = q;
          best_d = dq;
        }
      }
    }
    if (best > before + kMinGain) {
      m.set_point(v, TriMesh::Point(best_q.x(), best_q.y(), best_q.z()));
      s.vd(v) = best_d;
      return true;
    }
  }
  return false;
}

bool try_flips(RemeshState& s, FH f) {
  // Longest edge first: it is the one a cap lies on.
  for (const OpenMesh::EdgeHandle e : edges_by_length(s, f, /*longest_first=*/true)) {
    if (try_flip(s, e)) return true;
  }
  return false;
}

}  // namespace

std::size_t clean_low_quality(RemeshState& s) {
  TriMesh& m = s.mesh;
  std::size_t changes = 0;
  s.folded_facets_tolerated = true;
  for (int round = 0; round < kMaxRounds; ++round) {
    std::vector<std::pair<double, int>> queue;
    for (auto f : m.faces()) {
      if (m.status(f).deleted()) continue;
      const double a = s.face_alpha(f);
      if (a < kCleanupTarget) queue.emplace_back(a, f.idx());
    }
    std::sort(queue.begin(), queue.end());
    std::size_t this_round = 0;
    for (const auto& [alpha, index] : queue) {
      const FH f(index);
      if (m.status(f).deleted() || s.face_alpha(f) >= kCleanupTarget) continue;
      if (try_flips(s, f) || try_collapse(s, f) || try_move(s, f) || try_split(s, f)) {
        ++this_round;
      }
    }
    changes += this_round;
    if (this_round == 0) break;
  }
  s.folded_facets_tolerated = false;
  return changes;
}

}  // namespace acsmesh::remesh_ops
