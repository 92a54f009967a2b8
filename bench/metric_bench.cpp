// Throughput of the metric kernels the control space calls per node and per edge.
#include "acsmesh/metric.hpp"
#include "acsmesh/metric_gradation.hpp"
#include "acsmesh/metric_interpolation.hpp"
#include "acsmesh/metric_intersection.hpp"
#include "acsmesh/metric_length.hpp"
#include "acsmesh/metric_nonconformity.hpp"

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <array>
#include <random>
#include <vector>

namespace {

using acsmesh::Metric;

// A fixed pool of random anisotropic metrics (ratio up to 1e4) so the branch predictor and
// the eigen solvers see varied inputs.
struct Pool {
  std::vector<Metric> metrics;
  std::vector<Eigen::Vector3d> vectors;
  explicit Pool(std::size_t n) {
    std::mt19937_64 rng(42);
    std::normal_distribution<> g;
    std::uniform_real_distribution<> lh(std::log(1e-3), std::log(10.0));
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
      const Eigen::Vector3d h(std::exp(lh(rng)), std::exp(lh(rng)), std::exp(lh(rng)));
      metrics.push_back(Metric::from_sizes(h, q.normalized().toRotationMatrix()));
      vectors.emplace_back(g(rng), g(rng), g(rng));
    }
  }
};

const Pool& pool() {
  static const Pool p(1024);
  return p;
}

// Metrics as the pipeline makes them: anisotropy capped at γa = 2, sizes over four decades.
std::vector<Metric> pipeline_like_metrics() {
  std::mt19937_64 rng(43);
  std::normal_distribution<> g;
  std::uniform_real_distribution<> lh(std::log(1e-3), std::log(10.0));
  std::uniform_real_distribution<> ratio(0.0, std::log(2.0));
  std::vector<Metric> out;
  for (int i = 0; i < 1024; ++i) {
    const Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    const double lo = std::exp(lh(rng));
    const Eigen::Vector3d h(lo, lo * std::exp(ratio(rng)), lo * std::exp(ratio(rng)));
    out.push_back(Metric::from_sizes(h, q.normalized().toRotationMatrix()));
  }
  return out;
}

void BM_Intersect(benchmark::State& state) {
  const Pool& p = pool();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(acsmesh::intersect(p.metrics[i & 1023], p.metrics[(i + 7) & 1023]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Intersect);

// Pairs neither of which contains the other, with anisotropy ≤ 2: the fast path on the length
// forms that INT insertion takes.
void BM_IntersectCrossingWellConditioned(benchmark::State& state) {
  static const std::vector<std::pair<Metric, Metric>> pairs = [] {
    const std::vector<Metric> m = pipeline_like_metrics();
    std::vector<std::pair<Metric, Metric>> out;
    for (std::size_t i = 0; i < m.size(); ++i) {
      for (std::size_t j = i + 1; j < m.size() && out.size() < 1024; j += 97) {
        if (!acsmesh::metric_contains(m[i], m[j]) && !acsmesh::metric_contains(m[j], m[i])) {
          out.emplace_back(m[i], m[j]);
        }
      }
    }
    return out;
  }();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i % pairs.size()];
    benchmark::DoNotOptimize(acsmesh::intersect(a, b));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_IntersectCrossingWellConditioned);

void BM_MetricLength(benchmark::State& state) {
  const Pool& p = pool();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(acsmesh::metric_length(p.metrics[i & 1023], p.vectors[i & 1023]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MetricLength);

void BM_EdgeLengthMidpoint(benchmark::State& state) {
  const Pool& p = pool();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(acsmesh::edge_length_midpoint(
        p.metrics[i & 1023], p.metrics[(i + 3) & 1023], p.vectors[i & 1023]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EdgeLengthMidpoint);

void BM_EdgeLengthGeometric(benchmark::State& state) {
  const Pool& p = pool();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(acsmesh::edge_length_geometric(
        p.metrics[i & 1023], p.metrics[(i + 3) & 1023], p.vectors[i & 1023]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EdgeLengthGeometric);

// Trilinear octree blend: 8 corner metrics.
void BM_InterpolateLinear8(benchmark::State& state) {
  const Pool& p = pool();
  const std::array<double, 8> w{0.1, 0.2, 0.05, 0.15, 0.1, 0.1, 0.2, 0.1};
  std::size_t i = 0;
  for (auto _ : state) {
    const std::span<const Metric> corners(&p.metrics[(i * 8) & 1023], 8);
    benchmark::DoNotOptimize(acsmesh::interpolate_linear(corners, w));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_InterpolateLinear8);

void BM_InterpolateLogEuclidean8(benchmark::State& state) {
  const Pool& p = pool();
  const std::array<double, 8> w{0.1, 0.2, 0.05, 0.15, 0.1, 0.1, 0.2, 0.1};
  std::size_t i = 0;
  for (auto _ : state) {
    const std::span<const Metric> corners(&p.metrics[(i * 8) & 1023], 8);
    benchmark::DoNotOptimize(acsmesh::interpolate_log_euclidean(corners, w));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_InterpolateLogEuclidean8);

void BM_NonconformityLengthForm(benchmark::State& state) {
  const Pool& p = pool();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        acsmesh::nonconformity_length_form(p.metrics[i & 1023], p.metrics[(i + 5) & 1023]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NonconformityLengthForm);

void BM_BoundByGradation(benchmark::State& state) {
  const Pool& p = pool();
  std::size_t i = 0;
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (auto _ : state) {
    benchmark::DoNotOptimize(acsmesh::bound_by_gradation(
        origin, p.metrics[i & 1023], 0.01 * p.vectors[i & 1023], p.metrics[(i + 9) & 1023], 2.0));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BoundByGradation);

// The smoothing kernel on the same pairs, and on neighbour-like pairs (b = a grown by 30 %
// plus a small rotated anisotropic part), the case gradation smoothing mostly meets.
void BM_BoundLengthFormByGradation(benchmark::State& state) {
  const Pool& p = pool();
  const bool similar = state.range(0) != 0;
  std::vector<Eigen::Matrix3d> ta(1024), tai(1024), tb(1024);
  for (int j = 0; j < 1024; ++j) {
    ta[j] = p.metrics[j].length_form();
    tai[j] = ta[j].inverse();
    tb[j] = similar
                ? 1.3 * ta[j] + 0.1 * ta[(j + 9) & 1023].norm() / 3.0 * Eigen::Matrix3d::Identity()
                : p.metrics[(j + 9) & 1023].length_form();
  }
  std::size_t i = 0;
  Eigen::Matrix3d out;
  double lo = 0.0, hi = 0.0;
  for (auto _ : state) {
    const std::size_t j = i & 1023;
    benchmark::DoNotOptimize(acsmesh::bound_length_form_by_gradation(
        ta[j], tai[j], tb[j], 0.01 * p.vectors[j], std::log(2.0), out, lo, hi));
    benchmark::DoNotOptimize(out.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BoundLengthFormByGradation)->Arg(0)->Arg(1);

}  // namespace
