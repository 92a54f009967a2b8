// Tangential smoothing in the metric: each free vertex moves towards the metric-length
// weighted centroid of its neighbours (long edges pull harder, so metric lengths even out),
// within its tangent plane, then back onto the reference surface; curve vertices do the same
// along their curve with their two curve neighbours; corners stay. A move is kept only when
// every incident triangle stays valid and the worst α does not fall below
// min(old worst, kQualityFloor). Vertices are visited colour by colour (Gauss–Seidel over a
// greedy vertex colouring in index order): no two vertices of one colour share an edge or a
// face, so each colour's moves run in parallel and read only other colours' state, and the
// result does not depend on the thread count. A vertex that stayed put is not tried again
// until it or a neighbour changes (change_stamps.hpp): the same step would leave it again.

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include "remesh/chord_bound_cache.hpp"
#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

namespace {

constexpr double kQualityFloor = 0.4;  // moves may trade quality above this for better lengths
constexpr double kRelaxation = 0.5;
// A step shorter than this (metric units) is not taken. 0.01 moved 2.3x more for the same
// lengths; 0.045 against 0.03 halves the moves and ends the loop passes earlier (camelhead at
// --hausdorff 1e-3: 9 -> 5 passes, 0.74 -> 0.56 s) with the same length and α figures.
constexpr double kSettled = 0.045;
constexpr std::size_t kGrain = 256;  // vertices per parallel task

// α of the faces known so far in this sweep (NaN: not yet computed). A kept move stores the
// α its check computed: triangle_ok's α of an accepted triangle is face_alpha's, bit for bit
// (same corner order and sums; the normal's scale does not change a clearly positive sign).
// Within one colour a face has one vertex of that colour, so only that vertex's task reads or
// writes the face's entry.
struct FaceAlphaCache {
  std::vector<double> alpha;

  double get(const RemeshState& s, OpenMesh::FaceHandle f) {
    double& a = alpha[f.idx()];
    if (std::isnan(a)) a = s.face_alpha(f);
    return a;
  }
};

// A task's scratch: the α of v's faces after the move (vf order) and the guard point bounds
// of v's edges from v's end (voh order).
struct MoveScratch {
  std::vector<double> pending;
  std::vector<ChordBoundCache::Bounds> bounds;
};

bool try_move(RemeshState& s, OpenMesh::VertexHandle v, const Eigen::Vector3d& q,
              const VertexData& dq, FaceAlphaCache& cache, ChordBoundCache* chord_bounds,
              MoveScratch& scratch) {
  TriMesh& m = s.mesh;
  std::vector<double>& pending = scratch.pending;
  if (!s.near_input(q, dq.triangle)) return false;
  double old_worst = 2.0, new_worst = 2.0;
  pending.clear();
  const bool valid = for_each_moved_face(s, v, q, dq, [&](OpenMesh::FaceHandle f, double a) {
    old_worst = std::min(old_worst, cache.get(s, f));
    new_worst = std::min(new_worst, a);
    pending.push_back(a);
  });
  if (!valid) return false;
  if (new_worst < std::min(old_worst, kQualityFloor)) return false;
  // A curve vertex's feature edges must not cut the curve (a sharp turn of a boundary).
  if (dq.curve != kNoCurve) {
    for (auto h : m.voh_range(v)) {
      const EdgeData& ed = s.ed(m.edge_handle(h));
      const auto w = m.to_vertex_handle(h);
      if (ed.flags != 0 && !s.feature_chord_ok(ed.curve, q, dq, s.pos(w), s.vd(w))) return false;
    }
  }
  const bool guarded = s.p.hausdorff_tolerance > 0;
  const bool cached = guarded && chord_bounds && chord_bounds->active();
  if (guarded) {
    const double moved = (q - s.pos(v)).norm();
    scratch.bounds.clear();
    for (auto h : m.voh_range(v)) {
      ChordBoundCache::Bounds old;
      const bool known = cached && chord_bounds->lookup(m, s.stamps, m.edge_handle(h), v, old);
      scratch.bounds.emplace_back();
      if (!s.chord_near_input(q, s.pos(m.to_vertex_handle(h)), dq.triangle, known ? &old : nullptr,
                              moved, scratch.bounds.back())) {
        return false;
      }
    }
  }
  m.set_point(v, TriMesh::Point(q.x(), q.y(), q.z()));
  s.vd(v) = dq;
  s.stamps.changed(v);
  std::size_t i = 0;
  for (auto f : m.vf_range(v)) cache.alpha[f.idx()] = pending[i++];
  if (cached) {
    // Within a colour no other task touches v's edges: the writes do not race.
    const ChangeStamps::Moment now = s.stamps.now();
    i = 0;
    for (auto h : m.voh_range(v)) {
      chord_bounds->store(m, m.edge_handle(h), v, scratch.bounds[i++], now);
    }
  }
  return true;
}

// The movable vertices grouped by colour, each group in index order: colour(v) is the smallest
// colour none of v's lower-index neighbours has.
std::vector<std::vector<OpenMesh::VertexHandle>> colour_groups(const RemeshState& s) {
  const TriMesh& m = s.mesh;
  constexpr std::uint32_t kUncoloured = ~0u;
  std::vector<std::uint32_t> colour(m.n_vertices(), kUncoloured);
  std::vector<std::vector<OpenMesh::VertexHandle>> groups;
  std::vector<char> taken;
  for (auto v : m.vertices()) {
    if (m.status(v).deleted() || m.is_isolated(v) || s.vd(v).corner) continue;
    taken.assign(groups.size() + 1, 0);
    for (auto w : m.vv_range(v)) {
      const std::uint32_t c = colour[w.idx()];
      if (c != kUncoloured) taken[c] = 1;
    }
    const auto c =
        static_cast<std::uint32_t>(std::find(taken.begin(), taken.end(), 0) - taken.begin());
    if (c == groups.size()) groups.emplace_back();
    colour[v.idx()] = c;
    groups[c].push_back(v);
  }
  return groups;
}

// One vertex's smoothing step; true when it moved.
bool smooth_vertex(RemeshState& s, OpenMesh::VertexHandle v, FaceAlphaCache& cache,
                   ChordBoundCache* chord_bounds, MoveScratch& scratch) {
  TriMesh& m = s.mesh;
  const VertexData& d = s.vd(v);
  const Eigen::Vector3d p = s.pos(v);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weight = 0;
  for (auto h : m.voh_range(v)) {
    if (d.curve != kNoCurve) {
      // Curve vertices follow their curve neighbours only.
      const EdgeData& ed = s.ed(m.edge_handle(h));
      if (ed.flags == 0 || ed.curve != d.curve) continue;
    }
    const auto w = m.to_vertex_handle(h);
    const Eigen::Vector3d pw = s.pos(w);
    const double l = RemeshState::metric_length(d.tinv, s.vd(w).tinv, p, pw);
    sum += l * pw;
    weight += l;
  }
  if (!(weight > 0)) return false;
  // Half a step towards the weighted centroid: the fixed point balances Σ ℓᵢ (qᵢ − p) and the
  // half step does not overshoot it (a full step would swing between the neighbours).
  const Eigen::Vector3d target = p + kRelaxation * (sum / weight - p);
  // Settled vertices (a move below kSettled metric units) are not projected again.
  if ((d.tinv * (target - p)).norm() < kSettled) return false;
  Eigen::Vector3d q;
  VertexData dq;
  return place_moved_vertex(s, v, target, q, dq) &&
         try_move(s, v, q, dq, cache, chord_bounds, scratch);
}

}  // namespace

std::size_t smooth_vertices(RemeshState& s, ChordBoundCache* chord_bounds) {
  s.stamps.record_failures();
  FaceAlphaCache cache;
  cache.alpha.assign(s.mesh.n_faces(), std::numeric_limits<double>::quiet_NaN());
  tbb::combinable<std::size_t> moves([] { return std::size_t{0}; });
  for (const auto& group : colour_groups(s)) {
    // One tick per colour: a colour's moves read no state its other members write.
    s.stamps.tick();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, group.size(), kGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        MoveScratch scratch;
                        std::size_t& count = moves.local();
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          const OpenMesh::VertexHandle v = group[i];
                          // Nothing v's step reads changed since it last stayed put.
                          if (s.stamps.vertex_settled(v)) continue;
                          if (smooth_vertex(s, v, cache, chord_bounds, scratch)) {
                            ++count;
                          } else {
                            s.stamps.vertex_failed(v);
                          }
                        }
                      });
  }
  return moves.combine(std::plus<>());
}

}  // namespace acsmesh::remesh_ops
