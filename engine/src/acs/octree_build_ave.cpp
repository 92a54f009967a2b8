// AVE build (paper §4.2, method 2; authors' adaptAndInsertControlPoint + interpolate): sources
// are binned into leaves, a leaf is split while its sources disagree (max δ_T > split_delta) or
// one of them finds the leaf long (side > split_length); then every leaf corner gets the
// inverse-distance²-weighted linear-T mean of its leaf's sources, the remaining nodes are
// extrapolated ring by ring, and sizes are clamped. Smoothing follows in the caller.

#include <algorithm>
#include <cmath>
#include <functional>

#include "acsmesh/metric_clamp.hpp"
#include "acsmesh/metric_intersection.hpp"
#include "acsmesh/metric_length.hpp"
#include "acsmesh/metric_nonconformity.hpp"
#include "octree_algorithms.hpp"

namespace acsmesh::acs {

namespace {

// Pairwise δ is quadratic in the leaf's source count; beyond this many sources only a spread
// of reference sources is compared against all (documented in docs/control-space.md).
constexpr std::size_t kAllPairsLimit = 32;
constexpr std::size_t kReferenceSources = 8;
// Near-duplicate merging is quadratic too; larger final leaves skip it (IDW copes with
// coincident points through its distance floor).
constexpr std::size_t kMergeLimit = 256;
// Fraction of split_length below which a leaf's side no longer splits for disagreement.
constexpr double kDisagreementSide = 0.5;

struct Binned {
  std::vector<Metric> metric;
  std::vector<Eigen::Matrix3d> tinv;
  std::vector<Eigen::Vector3d> pos;  // clamped into the box
  std::vector<Eigen::Vector3d> g;    // lattice coordinates
  std::vector<std::uint8_t> alive;
};

bool needs_split(const OctreeData& d, std::int32_t c, const std::vector<std::int32_t>& in,
                 const Binned& b) {
  const double size = OctreeData::cell_size(d.cells[c].level);
  double side = 0.0;  // longest leaf side measured in any of its sources
  for (std::int32_t i : in) {
    for (int k = 0; k < 3; ++k) side = std::max(side, b.tinv[i].col(k).norm() * size * d.unit(k));
  }
  if (side > d.params.split_length) return true;
  // Disagreement only counts in leaves still longer than a requested element: below that the
  // mesher sees the leaf as one element anyway, and on noisy curvature neighbouring sources
  // always disagree, so this used to split until every source had its own leaf (bunny.off:
  // depth 12 and 2.8x the leaves of INT).
  if (in.size() < 2 || side <= kDisagreementSide * d.params.split_length) return false;
  const std::size_t refs = in.size() <= kAllPairsLimit ? in.size() : kReferenceSources;
  for (std::size_t r = 0; r < refs; ++r) {
    const std::size_t ri = in.size() <= kAllPairsLimit ? r : r * in.size() / refs;
    for (std::size_t j = (in.size() <= kAllPairsLimit ? r + 1 : 0); j < in.size(); ++j) {
      if (j == ri) continue;
      if (nonconformity_length_form(b.metric[in[ri]], b.metric[in[j]]) > d.params.split_delta) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace

std::size_t build_ave(OctreeData& d, std::span<const MetricSource> sources) {
  d.reset();
  const std::size_t n = sources.size();
  Binned b;
  b.metric.reserve(n);
  b.alive.assign(n, 1);
  for (const MetricSource& s : sources) {
    b.metric.push_back(clamped_source_metric(d, s));
    b.tinv.push_back(b.metric.back().inverse_length_form());
    b.pos.push_back(s.position.cwiseMax(d.box.min()).cwiseMin(d.box.max()));
    b.g.push_back(d.to_lattice(s.position));
  }
  std::vector<std::vector<std::int32_t>> bins(d.cells.size());
  for (std::size_t i = 0; i < n; ++i) bins[d.locate(b.g[i])].push_back(static_cast<std::int32_t>(i));

  std::vector<std::int32_t> stack;
  for (std::size_t c = 0; c < bins.size(); ++c) {
    if (!bins[c].empty()) stack.push_back(static_cast<std::int32_t>(c));
  }
  const std::function<void(std::int32_t)> on_split = [&](std::int32_t c) {
    bins.resize(d.cells.size());
    std::vector<std::int32_t> in = std::move(bins[c]);
    bins[c].clear();
    const std::int32_t first = d.cells[c].first_child;
    const double half = OctreeData::cell_size(d.cells[c].level) / 2;
    for (std::int32_t i : in) {
      int o = 0;
      for (int k = 0; k < 3; ++k) {
        if (b.g[i](k) >= d.cells[c].origin[k] + half) o |= 1 << k;
      }
      bins[first + o].push_back(i);
    }
    for (int o = 0; o < 8; ++o) {
      if (!bins[first + o].empty()) stack.push_back(first + o);
    }
  };
  std::size_t splits = 0;
  while (!stack.empty()) {
    const std::int32_t c = stack.back();
    stack.pop_back();
    if (!d.is_leaf(c) || d.cells[c].level >= d.params.max_depth) continue;
    if (needs_split(d, c, bins[c], b)) splits += d.split(c, nullptr, &on_split);
  }
  bins.resize(d.cells.size());

  // Interpolation: IDW (1/d²) mean of T over the sources of every leaf sharing a node.
  const std::size_t nodes = d.t.size();
  std::vector<Eigen::Matrix3d> sum_t(nodes, Eigen::Matrix3d::Zero());
  std::vector<double> sum_w(nodes, 0.0);
  const double floor2 = std::pow(1e-9 * d.box.diagonal().norm(), 2);
  for (std::size_t c = 0; c < bins.size(); ++c) {
    std::vector<std::int32_t>& in = bins[c];
    if (in.empty()) continue;
    if (in.size() <= kMergeLimit) {
      for (std::size_t i = 0; i < in.size(); ++i) {
        if (!b.alive[in[i]]) continue;
        for (std::size_t j = i + 1; j < in.size(); ++j) {
          if (!b.alive[in[j]]) continue;
          if (metric_length(b.metric[in[i]], b.pos[in[j]] - b.pos[in[i]]) <
              d.params.merge_distance) {
            b.metric[in[i]] = intersect(b.metric[in[i]], b.metric[in[j]]);
            b.alive[in[j]] = 0;
          }
        }
      }
    }
    for (std::int32_t node : d.cells[c].corner) {
      const Eigen::Vector3d x = d.position(node);
      for (std::int32_t i : in) {
        if (!b.alive[i]) continue;
        const double w = 1.0 / std::max((x - b.pos[i]).squaredNorm(), floor2);
        sum_t[node] += w * b.metric[i].length_form();
        sum_w[node] += w;
      }
    }
  }
  std::vector<std::uint8_t> valued(nodes, 0);
  std::vector<std::int32_t> ring;
  for (std::size_t i = 0; i < nodes; ++i) {
    if (sum_w[i] > 0.0) {
      d.set_node(static_cast<std::int32_t>(i), sum_t[i] / sum_w[i]);
      valued[i] = 1;
      ring.push_back(static_cast<std::int32_t>(i));
    }
  }
  // Extrapolation ring by ring: a node next to valued ones takes their mean.
  std::array<std::int32_t, 6> nbs;
  std::vector<std::uint8_t> queued(nodes, 0);
  while (!ring.empty()) {
    std::vector<std::int32_t> next;
    for (std::int32_t a : ring) {
      const int k = d.neighbours(a, nbs);
      for (int i = 0; i < k; ++i) {
        if (!valued[nbs[i]] && !queued[nbs[i]]) {
          queued[nbs[i]] = 1;
          next.push_back(nbs[i]);
        }
      }
    }
    std::vector<Eigen::Matrix3d> values(next.size());
    for (std::size_t j = 0; j < next.size(); ++j) {
      const int k = d.neighbours(next[j], nbs);
      Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
      int m = 0;
      for (int i = 0; i < k; ++i) {
        if (valued[nbs[i]]) {
          s += d.t[nbs[i]];
          ++m;
        }
      }
      values[j] = s / m;  // m >= 1: next[j] was reached from a valued node
    }
    for (std::size_t j = 0; j < next.size(); ++j) {
      d.set_node(next[j], values[j]);
      valued[next[j]] = 1;
    }
    ring = std::move(next);
  }
  // Nodes no source reaches keep the maximum metric from reset(). Clamp the rest.
  for (std::size_t i = 0; i < nodes; ++i) {
    const auto ni = static_cast<std::int32_t>(i);
    if (d.hmin[ni] >= d.params.h_min && d.hmax[ni] <= d.params.h_max) continue;
    const Metric m = clamp_sizes(Metric::from_length_form(d.t[ni]), d.params.h_min,
                                 d.params.h_max);
    d.set_node(ni, m.length_form());
  }
  return splits;
}

}  // namespace acsmesh::acs
