// Gradation smoothing in heap order (paper §4.2 "smoothing", DESIGN §4): the node with the
// smallest size is final when popped — as in Dijkstra's algorithm, nothing coarser can refine
// it — and it bounds each edge neighbour b by b ∩ grown(a). Only nodes that change are pushed
// again, so an incremental update that seeds the heap with its changed nodes does local work.

#include <cmath>
#include <functional>
#include <queue>
#include <utility>

#include "acsmesh/metric_gradation.hpp"
#include "octree_algorithms.hpp"

namespace acsmesh::acs {

namespace {
// Relative change of T (Frobenius) below which a bounded neighbour counts as unchanged; well
// above the rounding of intersect() (~1e-15) and far below any size that matters.
constexpr double kChangeTolerance = 1e-9;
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
  SmoothResult r;
  std::array<std::int32_t, 6> nbs;
  while (!heap.empty()) {
    const auto [k, a] = heap.top();
    heap.pop();
    if (k != d.hmin[a]) continue;  // stale: a newer, smaller entry exists
    if (!popped[a]) {
      popped[a] = 1;
      ++r.touched;
    }
    const int count = d.neighbours(a, nbs);
    const Eigen::Vector3d xa = d.position(a);
    const Metric ma = Metric::from_length_form(d.t[a]);
    for (int i = 0; i < count; ++i) {
      const std::int32_t b = nbs[i];
      const Eigen::Vector3d xb = d.position(b);
      // Cheap exit: grown(a) has every size >= hmin_a·(1 + ℓ·ln β) with ℓ >= |e|/hmax_a, so
      // if b is no coarser than that in any direction it cannot change.
      const double beta = edge_ratio(d, flags, a, b);
      const double len = (xb - xa).norm();
      if (d.hmax[b] <= d.hmin[a] * (1.0 + len / d.hmax[a] * std::log(beta))) continue;
      const Metric mb = Metric::from_length_form(d.t[b]);
      const Metric nb = bound_by_gradation(xa, ma, xb, mb, beta);
      const Eigen::Matrix3d& tb = nb.length_form();
      if ((tb - d.t[b]).norm() > kChangeTolerance * d.t[b].norm()) {
        d.set_node(b, tb);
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
