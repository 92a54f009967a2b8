// Gradation smoothing in heap order (paper §4.2 "smoothing", DESIGN §4): the node with the
// smallest size is final when popped — as in Dijkstra's algorithm, nothing coarser can refine
// it — and it bounds each edge neighbour b by b ∩ grown(a). Only nodes that change are pushed
// again, so an incremental update that seeds the heap with its changed nodes does local work.

#include <Eigen/LU>

#include <cmath>

#include "acsmesh/metric_gradation.hpp"
#include "gradation_queue.hpp"
#include "octree_algorithms.hpp"

namespace acsmesh::acs {

namespace {
// Relative change of T (Frobenius) below which a bounded neighbour counts as unchanged; well
// above the rounding of the bound (~1e-13) and far below any size that matters.
constexpr double kChangeTolerance = 1e-9;

// Node edges and hanging flags found on first use (8 point locations each; a node is popped
// several times when anisotropic bounds come back), kept in d.scratch. Construction sizes the
// scratch for the current nodes (amortised: it only grows), destruction resets the entries
// used, also when smoothing throws, so the next run starts clean.
class NodeInfo {
 public:
  explicit NodeInfo(OctreeData& d) : d_(d), s_(d.scratch) {
    const std::size_t n = d.t.size();
    if (s_.count.size() < n) {
      s_.nbs.resize(n);
      s_.count.resize(n, -1);
      s_.flags.resize(n, 0);
    }
    segments_ = d.params.gradation == GradationMode::kSegments;
  }
  ~NodeInfo() {
    for (std::int32_t a : s_.used) {
      s_.count[a] = -1;
      s_.flags[a] = 0;
    }
    s_.used.clear();
  }
  NodeInfo(const NodeInfo&) = delete;
  NodeInfo& operator=(const NodeInfo&) = delete;

  int neighbours(std::int32_t a, const std::int32_t*& out) {
    ensure(a);
    out = s_.nbs[a].data();
    return s_.count[a];
  }
  // One of the 27 real points of a leaf interpolated through its virtual subdivision
  // (hanging_flags, computed locally).
  bool hanging(std::int32_t a) {
    ensure(a);
    return (s_.flags[a] & SmoothScratch::kHanging) != 0;
  }
  // Sets flag f on a; true when it was not set before.
  bool mark(std::int32_t a, std::uint8_t f) {
    ensure(a);
    if (s_.flags[a] & f) return false;
    s_.flags[a] |= f;
    return true;
  }

 private:
  void ensure(std::int32_t a) {
    if (s_.count[a] >= 0) return;
    bool h = false;
    s_.count[a] = static_cast<std::int8_t>(d_.neighbours(a, s_.nbs[a], &h));
    if (h && segments_) s_.flags[a] |= SmoothScratch::kHanging;
    s_.used.push_back(a);
  }

  const OctreeData& d_;
  SmoothScratch& s_;
  bool segments_ = true;
};
}  // namespace

std::vector<std::uint8_t> hanging_flags(const OctreeData& d) {
  std::vector<std::uint8_t> f(d.t.size(), 0);
  if (d.params.gradation != GradationMode::kSegments) return f;
  for (const Cell& c : d.cells) {
    if (c.first_child >= 0 || c.sub < 0) continue;
    for (std::int32_t n : d.subdiv[c.sub]) {
      if (n >= 0) f[n] = 1;
    }
  }
  return f;
}

double edge_ratio(const OctreeData& d, const std::vector<std::uint8_t>& flags, std::int32_t a,
                  std::int32_t b) {
  const double beta = edge_gradation_ratio(d.params);
  return flags[a] && flags[b] ? std::sqrt(beta) : beta;
}

SmoothResult smooth_gradation(OctreeData& d, std::span<const std::int32_t> seeds, bool all) {
  std::vector<GradationQueue::Entry> init;
  if (all) {
    const std::size_t n = d.t.size();
    init.reserve(n);
    for (std::size_t i = 0; i < n; ++i) init.emplace_back(d.hmin[i], static_cast<std::int32_t>(i));
  } else {
    init.reserve(seeds.size());
    for (std::int32_t s : seeds) init.emplace_back(d.hmin[s], s);
  }
  GradationQueue heap(std::move(init));
  NodeInfo info(d);
  const double beta = edge_gradation_ratio(d.params);
  SmoothResult r;
  Eigen::Matrix3d tb_new;
  while (!heap.empty()) {
    const auto [k, a] = heap.pop();
    if (k != d.hmin[a]) continue;  // stale: a newer, smaller entry exists
    if (info.mark(a, SmoothScratch::kPopped)) ++r.touched;
    const std::int32_t* nbs = nullptr;
    const int count = info.neighbours(a, nbs);
    const bool a_hanging = info.hanging(a);
    const Eigen::Vector3d xa = d.position(a);
    const Eigen::Matrix3d ta = d.t[a];
    const Eigen::Matrix3d ta_inv = ta.inverse();
    // ln of the edge ratio from a; edges between two real points of a virtual subdivision get
    // half of it (their derived neighbours can differ by twice the slope, docs "gradation").
    const double log_beta = edge_log_ratio_from(d.params, beta, ta, ta_inv);
    for (int i = 0; i < count; ++i) {
      const std::int32_t b = nbs[i];
      const Eigen::Vector3d e = d.position(b) - xa;
      const double lb = a_hanging && info.hanging(b) ? 0.5 * log_beta : log_beta;
      // Cheap exit: grown(a) has every size >= hmin_a·(1 + ℓ·ln β) with ℓ >= |e|/hmax_a, so
      // if b is no coarser than that in any direction it cannot change.
      if (d.hmax[b] <= d.hmin[a] * (1.0 + e.norm() / d.hmax[a] * lb)) continue;
      double lo = 0.0, hi = 0.0;
      if (!bound_length_form_by_gradation(ta, ta_inv, d.t[b], e, lb, tb_new, lo, hi)) continue;
      if ((tb_new - d.t[b]).norm() > kChangeTolerance * d.t[b].norm()) {
        d.set_node(b, tb_new, lo, hi);
        heap.push(d.hmin[b], b);
        if (info.mark(b, SmoothScratch::kChanged)) ++r.changed;
      }
    }
  }
  return r;
}

}  // namespace acsmesh::acs
