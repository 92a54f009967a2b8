// Edge collapse: edges shorter than the collapse length in the metric (boundary length for
// feature edges) are collapsed, shortest first, when the result stays valid: topology
// (OpenMesh's link condition plus a guard for closed tetrahedra), features (corners stay, a
// feature vertex only slides along its own curve, interior edges never pull a feature vertex),
// geometry (no inverted, degenerate or low-quality triangle, no edge above the split length)
// and the Hausdorff guard on the new edges.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "acsmesh/prepared_mesh.hpp"
#include "remesh/collapse_link_condition.hpp"
#include "remesh/collapse_queue.hpp"
#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

bool collapse_features_allow(const RemeshState& s, OpenMesh::HalfedgeHandle h) {
  const TriMesh& m = s.mesh;
  const auto v0 = m.from_vertex_handle(h), v1 = m.to_vertex_handle(h);
  const VertexData& d0 = s.vd(v0);
  if (d0.corner) return false;
  const auto e = m.edge_handle(h);
  if (s.is_feature(e)) {
    // Along its own curve only: v0 slides into v1 on the same curve (or its end corner).
    return d0.curve != kNoCurve && d0.curve == s.ed(e).curve &&
           (s.vd(v1).corner || s.vd(v1).curve == d0.curve);
  }
  // An interior edge must not remove a feature vertex.
  return d0.curve == kNoCurve;
}

double collapse_shape_quality(const RemeshState& s, OpenMesh::HalfedgeHandle h,
                              double length_scale) {
  const TriMesh& m = s.mesh;
  const auto v0 = m.from_vertex_handle(h), v1 = m.to_vertex_handle(h);
  const Eigen::Vector3d p1 = s.pos(v1);
  const VertexData& d1 = s.vd(v1);
  const bool feature_edge = s.is_feature(m.edge_handle(h));
  // No new edge may be long enough to need a split: the cheapest test, so it goes first (the
  // result is the same in any order, every test only rejects).
  for (auto hh : m.voh_range(v0)) {
    const auto w = m.to_vertex_handle(hh);
    if (w == v1) continue;
    const double limit =
        length_scale * (s.is_feature(m.edge_handle(hh)) || feature_edge ? s.p.split_length_boundary
                                                                        : s.p.split_length);
    if (RemeshState::metric_length(d1.tinv, s.vd(w).tinv, p1, s.pos(w)) > limit) return -1.0;
  }
  double worst = 2.0;
  // v0's faces through its outgoing halfedges, without the face circulators (a third of this
  // function on bunny_loop2). The corners go in fv_range's order, from the face's own halfedge,
  // so that the α sums round as before.
  for (auto hh : m.voh_range(v0)) {
    if (m.is_boundary(hh)) continue;
    const auto f0 = m.halfedge_handle(m.face_handle(hh));
    const auto f1 = m.next_halfedge_handle(f0);
    const std::array<OpenMesh::VertexHandle, 3> vs = {
        m.to_vertex_handle(f0), m.to_vertex_handle(f1),
        m.to_vertex_handle(m.next_halfedge_handle(f1))};
    if (vs[0] == v1 || vs[1] == v1 || vs[2] == v1) continue;  // removed by the collapse
    std::array<Eigen::Vector3d, 3> ps;
    std::array<const VertexData*, 3> ds;
    for (int i = 0; i < 3; ++i) {
      ps[i] = vs[i] == v0 ? p1 : s.pos(vs[i]);
      ds[i] = vs[i] == v0 ? &d1 : &s.vd(vs[i]);
    }
    double q;
    if (!s.triangle_ok(ps[0], ps[1], ps[2], *ds[0], *ds[1], *ds[2], q)) return -1.0;
    worst = std::min(worst, q);
  }
  return worst;
}

namespace {

// Where the guard's walks for new edge v1-w start: v0's input triangle when v0 lies nearer the
// edge's midpoint than v1 (and w) do, else v1's. Walks from v1's alone crossed half of every
// new edge, many input triangles on a start mesh finer than the sizes (bunny_loop2's collapse
// sweep: 4.3-4.5 -> 3.9 s). A walk's answer can depend on where it starts, so outputs may
// differ slightly, within the same tolerance.
std::uint32_t chord_hint(const RemeshState& s, OpenMesh::VertexHandle v0, const Eigen::Vector3d& p1,
                         const VertexData& d1, const Eigen::Vector3d& pw) {
  const Eigen::Vector3d mid = 0.5 * (p1 + pw);
  return (s.pos(v0) - mid).squaredNorm() < (p1 - mid).squaredNorm() ? s.vd(v0).triangle
                                                                    : d1.triangle;
}

}  // namespace

bool collapse_stays_near_input(const RemeshState& s, OpenMesh::HalfedgeHandle h) {
  const TriMesh& m = s.mesh;
  const auto v0 = m.from_vertex_handle(h), v1 = m.to_vertex_handle(h);
  const Eigen::Vector3d p1 = s.pos(v1);
  const VertexData& d1 = s.vd(v1);
  const bool feature_edge = s.is_feature(m.edge_handle(h));
  // The opposite vertices of the two removed triangles are v1's neighbours already: v1 stays
  // where it is, so edges v1-vl and v1-vr are neither new nor moved and need no guard walk.
  OpenMesh::VertexHandle vl, vr;
  if (!m.is_boundary(h)) vl = m.to_vertex_handle(m.next_halfedge_handle(h));
  const auto opp = m.opposite_halfedge_handle(h);
  if (!m.is_boundary(opp)) vr = m.to_vertex_handle(m.next_halfedge_handle(opp));
  for (auto hh : m.voh_range(v0)) {
    const auto w = m.to_vertex_handle(hh);
    if (w == v1) continue;
    const auto e = m.edge_handle(hh);
    const Eigen::Vector3d pw = s.pos(w);
    if (w != vl && w != vr && !s.chord_near_input(p1, pw, chord_hint(s, v0, p1, d1, pw))) {
      return false;
    }
    // v0's other curve edge becomes v1-w: it must not cut the curve.
    if (feature_edge && s.is_feature(e) &&
        !s.feature_chord_ok(s.ed(e).curve, p1, d1, pw, s.vd(w))) {
      return false;
    }
  }
  return true;
}

double collapse_quality(const RemeshState& s, OpenMesh::HalfedgeHandle h, double length_scale) {
  const double q = collapse_shape_quality(s, h, length_scale);
  return q >= 0 && collapse_stays_near_input(s, h) ? q : -1.0;
}

namespace {

// The worst α of the faces around v0 and v1 now.
double current_quality(const RemeshState& s, OpenMesh::HalfedgeHandle h) {
  const TriMesh& m = s.mesh;
  double worst = 2.0;
  for (auto v : {m.from_vertex_handle(h), m.to_vertex_handle(h)}) {
    for (auto f : m.vf_range(v)) worst = std::min(worst, s.face_alpha(f));
  }
  return worst;
}

}  // namespace

bool collapse_topology_allows(const RemeshState& s, OpenMesh::HalfedgeHandle h) {
  const TriMesh& m = s.mesh;
  if (!collapse_keeps_manifold(m, h)) return false;
  const auto v0 = m.from_vertex_handle(h), v1 = m.to_vertex_handle(h);
  if (m.valence(v0) <= 3 && m.valence(v1) <= 3) return false;
  for (auto hh : {h, m.opposite_halfedge_handle(h)}) {
    if (m.is_boundary(hh)) continue;
    const auto opp = m.to_vertex_handle(m.next_halfedge_handle(hh));
    // An opposite vertex of valence 3 would end with valence 2.
    if (m.valence(opp) <= 3 && !m.is_boundary(opp)) return false;
  }
  return true;
}

void collapse_edge(RemeshState& s, OpenMesh::HalfedgeHandle h) {
  s.stamps.tick();
  collapse_edge_in_place(s, h);
  s.deleted_since_compact = true;
}

void collapse_edge_in_place(RemeshState& s, OpenMesh::HalfedgeHandle h) {
  TriMesh& m = s.mesh;
  // The two edges of each removed triangle merge into one: keep the feature data of either.
  const auto v1 = m.to_vertex_handle(h);
  std::array<std::pair<OpenMesh::VertexHandle, EdgeData>, 2> merged;
  int n_merged = 0;
  for (auto hh : {h, m.opposite_halfedge_handle(h)}) {
    if (m.is_boundary(hh)) continue;
    // The triangle's other two edges: v1-opp and opp-v0 for h (v0 -> v1), v0-opp and opp-v1
    // for its opposite (read off the triangle, no search around v0 and v1).
    const auto next = m.next_halfedge_handle(hh);
    const auto after = m.next_halfedge_handle(next);
    const auto opp = m.to_vertex_handle(next);
    const auto e0 = m.edge_handle(hh == h ? after : next);
    const auto e1 = m.edge_handle(hh == h ? next : after);
    merged[n_merged++] = std::make_pair(opp, s.is_feature(e1) ? s.ed(e1) : s.ed(e0));
  }
  m.collapse(h);
  s.stamps.changed_with_ring(v1);  // v0's neighbours are v1's now
  for (int i = 0; i < n_merged; ++i) {
    const auto hh = m.find_halfedge(v1, merged[i].first);
    if (hh.is_valid()) s.ed(m.edge_handle(hh)) = merged[i].second;
  }
}

double collapse_threshold(const RemeshState& s, OpenMesh::EdgeHandle e) {
  return s.is_feature(e) ? s.p.collapse_length_boundary : s.p.collapse_length;
}

// The α is needed on both sides to rank them; the link condition and the Hausdorff guard, the
// costly tests, run on the better side first and on the other only when the better one fails
// them (every test only rejects, so the choice is the same as testing both).
OpenMesh::HalfedgeHandle choose_collapse(const RemeshState& s, OpenMesh::EdgeHandle e,
                                         double below_length) {
  const TriMesh& m = s.mesh;
  if (m.status(e).deleted() || s.edge_length(e) >= below_length) {
    return OpenMesh::HalfedgeHandle();
  }
  // The current worst α only matters for a collapse below the quality floor: computed then.
  double before = std::numeric_limits<double>::quiet_NaN();
  auto quality_before = [&] {
    if (std::isnan(before)) before = current_quality(s, m.halfedge_handle(e, 0));
    return before;
  };
  std::array<std::pair<OpenMesh::HalfedgeHandle, double>, 2> sides;
  int n_sides = 0;
  for (int side = 0; side < 2; ++side) {
    const auto h = m.halfedge_handle(e, side);
    if (!collapse_features_allow(s, h)) continue;
    const double q = collapse_shape_quality(s, h);
    if (q < 0 || (q < s.p.min_quality && q <= quality_before())) continue;
    sides[n_sides++] = {h, q};
  }
  if (n_sides == 2 && sides[1].second > sides[0].second) std::swap(sides[0], sides[1]);
  for (int i = 0; i < n_sides; ++i) {
    const auto h = sides[i].first;
    if (collapse_topology_allows(s, h) && collapse_stays_near_input(s, h)) return h;
  }
  return OpenMesh::HalfedgeHandle();
}

namespace {

// Queue entries chosen for together, in parallel, against the mesh as the batch starts.
// Batches are small against a large mesh, so most choices still hold when their turn comes;
// below kParallelQueue entries every choice is made in turn. bunny_loop2's sweeps choose again
// in turn for 170 k of their 674 k live entries with batches of 2 048, 109 k with 1 024 and
// 67 k with 512; 1 024 and 512 are equally fast (collapses 4.0 -> 3.6 s).
constexpr std::size_t kBatch = 1024;
constexpr std::size_t kParallelQueue = 4 * kBatch;
constexpr std::size_t kChoiceGrain = 64;

}  // namespace

std::size_t collapse_short_edges(RemeshState& s) {
  // Twice: the second cut counts only the vertices the first left, so its borders fall
  // elsewhere and it takes most of the edges the first left along its borders (bunny_loop2:
  // 39 830 more collapses in parallel; the sweep then makes 19 061 from 58 605 entries, not
  // 58 601 from 173 317).
  std::size_t within_regions = collapse_within_regions(s);
  if (within_regions > 0) within_regions += collapse_within_regions(s);
  TriMesh& m = s.mesh;
  // Reserved for every live edge: on a fine start mesh most edges are short, and growing by
  // doubling would hold the old and new buffers at once at the remesh's memory peak
  // (bunny_loop2 without regions: 50 MB against 27 MB, as pairs). Not for every edge: after
  // the regions' collapses 87 % of the edges are deleted ones, and the live ones' queue fits
  // in the memory the regions freed (4 MB less at the remesh's peak).
  std::size_t live_edges = 0;
  for ([[maybe_unused]] auto e : m.edges()) ++live_edges;  // the range skips deleted edges
  std::vector<QueuedEdge> queue;
  queue.reserve(live_edges);
  for (auto e : m.edges()) {
    if (m.status(e).deleted()) continue;
    const double l = s.edge_length(e);
    if (l < collapse_threshold(s, e)) queue.push_back({static_cast<float>(l), e.idx()});
  }
  // The mesh has not changed since the lengths were taken, so they are the same when asked again.
  sort_by_length(queue, [&](int e) { return s.edge_length(OpenMesh::EdgeHandle(e)); });
  // Shortest first, each edge against the mesh its predecessors left. The collapses of a batch
  // are chosen ahead in parallel against the mesh as the batch starts; in turn, a choice whose
  // edge's surroundings changed since is made again, so the result is the one of choosing for
  // every edge in turn, for any thread count. Only the collapses themselves are sequential.
  // Within the sweep only collapses change the mesh, and nothing moves: a collapse stamps its
  // kept vertex and that vertex's new ring, which holds every vertex whose ring, valence or
  // incident edges it edited. A choice reads the rings of the edge's ends and the valences of
  // its triangles' apexes, so it stands while none of these four vertices carries a later stamp.
  const bool ahead = s.judge_ahead && queue.size() >= kParallelQueue;
  std::vector<OpenMesh::HalfedgeHandle> choices(ahead ? kBatch : 0);
  std::size_t collapses = 0;
  for (std::size_t begin = 0; begin < queue.size(); begin += kBatch) {
    const std::size_t end = std::min(queue.size(), begin + kBatch);
    const ChangeStamps::Moment judged = s.stamps.now();
    if (ahead) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, kChoiceGrain),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                            // Collapses of earlier batches removed it: its turn skips it
                            // (bunny_loop2's first pass: 60 % of the entries judged ahead).
                            const OpenMesh::EdgeHandle e(queue[i].edge);
                            if (m.status(e).deleted()) continue;
                            choices[i - begin] = choose_collapse(s, e, collapse_threshold(s, e));
                          }
                        });
    }
    for (std::size_t i = begin; i < end; ++i) {
      const OpenMesh::EdgeHandle e(queue[i].edge);
      if (m.status(e).deleted()) continue;
      const OpenMesh::HalfedgeHandle chosen = ahead && s.stamps.edge_unchanged_since(e, judged)
                                                  ? choices[i - begin]
                                                  : choose_collapse(s, e, collapse_threshold(s, e));
      if (!chosen.is_valid()) continue;
      collapse_edge(s, chosen);
      ++collapses;
    }
  }
  return within_regions + collapses;
}

}  // namespace acsmesh::remesh_ops
