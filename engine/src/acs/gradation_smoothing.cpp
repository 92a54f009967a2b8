// Gradation smoothing in heap order (paper §4.2 "smoothing", DESIGN §4): the node with the
// smallest size is final when popped — as in Dijkstra's algorithm, nothing coarser can refine
// it — and it bounds each edge neighbour b by b ∩ grown(a). Only nodes that change are pushed
// again, so an incremental update that seeds the heap with its changed nodes does local work.

#include <Eigen/LU>

#include <cmath>
#include <functional>
#include <memory>
#include <queue>
#include <utility>

#include "acsmesh/metric_gradation.hpp"
#include "octree_algorithms.hpp"

namespace acsmesh::acs {

namespace {
// Relative change of T (Frobenius) below which a bounded neighbour counts as unchanged; well
// above the rounding of the bound (~1e-13) and far below any size that matters.
constexpr double kChangeTolerance = 1e-9;

// Node edges found on first use: a node is popped several times (anisotropic bounds can come
// back), and each lookup costs 8 point locations.
class NeighbourCache {
 public:
  explicit NeighbourCache(std::size_t n)
      : nbs_(std::make_unique<std::array<std::int32_t, 6>[]>(n)), count_(n, -1) {}
  int get(const OctreeData& d, std::int32_t a, const std::int32_t*& out) {
    if (count_[a] < 0) count_[a] = static_cast<std::int8_t>(d.neighbours(a, nbs_[a]));
    out = nbs_[a].data();
    return count_[a];
  }

 private:
  std::unique_ptr<std::array<std::int32_t, 6>[]> nbs_;
  std::vector<std::int8_t> count_;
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
  const std::vector<std::uint8_t> flags = hanging_flags(d);
  using Entry = std::pair<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  const std::size_t n = d.t.size();
  std::vector<std::uint8_t> popped(n, 0), changed(n, 0);
  if (all) {
    std::vector<Entry> init;
    init.reserve(n);
    for (std::size_t i = 0; i < n; ++i) init.emplace_back(d.hmin[i], static_cast<std::int32_t>(i));
    heap = decltype(heap)(std::greater<>(), std::move(init));
  } else {
    for (std::int32_t s : seeds) heap.emplace(d.hmin[s], s);
  }
  NeighbourCache cache(n);
  const double beta = edge_gradation_ratio(d.params);
  SmoothResult r;
  Eigen::Matrix3d tb_new;
  while (!heap.empty()) {
    const auto [k, a] = heap.top();
    heap.pop();
    if (k != d.hmin[a]) continue;  // stale: a newer, smaller entry exists
    if (!popped[a]) {
      popped[a] = 1;
      ++r.touched;
    }
    const std::int32_t* nbs = nullptr;
    const int count = cache.get(d, a, nbs);
    const Eigen::Vector3d xa = d.position(a);
    const Eigen::Matrix3d ta = d.t[a];
    const Eigen::Matrix3d ta_inv = ta.inverse();
    // ln of the edge ratio from a; edges between two real points of a virtual subdivision get
    // half of it (their derived neighbours can differ by twice the slope, docs "gradation").
    const double log_beta = edge_log_ratio_from(d.params, beta, ta, ta_inv);
    for (int i = 0; i < count; ++i) {
      const std::int32_t b = nbs[i];
      const Eigen::Vector3d e = d.position(b) - xa;
      const double lb = flags[a] && flags[b] ? 0.5 * log_beta : log_beta;
      // Cheap exit: grown(a) has every size >= hmin_a·(1 + ℓ·ln β) with ℓ >= |e|/hmax_a, so
      // if b is no coarser than that in any direction it cannot change.
      if (d.hmax[b] <= d.hmin[a] * (1.0 + e.norm() / d.hmax[a] * lb)) continue;
      double lo = 0.0, hi = 0.0;
      if (!bound_length_form_by_gradation(ta, ta_inv, d.t[b], e, lb, tb_new, lo, hi)) continue;
      if ((tb_new - d.t[b]).norm() > kChangeTolerance * d.t[b].norm()) {
        d.set_node(b, tb_new, lo, hi);
        heap.emplace(d.hmin[b], b);
        if (!changed[b]) {
          changed[b] = 1;
          ++r.changed;
        }
      }
    }
  }
  return r;
}

}  // namespace acsmesh::acs
