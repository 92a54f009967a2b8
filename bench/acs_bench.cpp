// Control-space micro-benchmarks: batched query throughput inside the box, INT build from
// 100k sphere sources, and incremental updates of 1000 sources against a full rebuild (a
// coarse-to-fine patch, and the local field refined by a factor in a region).

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "acsmesh/octree_control_space.hpp"

namespace {

using acsmesh::BuildMethod;
using acsmesh::ControlSpaceParameters;
using acsmesh::Metric;
using acsmesh::MetricSource;
using acsmesh::OctreeControlSpace;

const Eigen::AlignedBox3d kBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());

ControlSpaceParameters params() {
  ControlSpaceParameters p;
  p.h_max = 0.2;
  p.h_min = 1e-4;
  return p;
}

// Anisotropic curvature-like sources on a sphere (size h..2h along the surface, 2× normal).
std::vector<MetricSource> sphere_sources(int count, unsigned seed, double h) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<> g;
  std::vector<MetricSource> s;
  s.reserve(count);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d a =
        std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    Eigen::Matrix3d r;
    r.col(0) = n.cross(a).normalized();
    r.col(1) = n.cross(r.col(0));
    r.col(2) = n;
    const double ht = h * (1.5 + 0.5 * n.z());
    s.push_back({Eigen::Vector3d::Constant(0.5) + 0.35 * n, Metric::from_sizes(ht, ht, 2 * ht, r),
                 acsmesh::SourceOrigin::kAnalytic});
  }
  return s;
}

void BM_AcsBatchedQuery(benchmark::State& state) {
  OctreeControlSpace cs(kBox, params());
  cs.build(sphere_sources(20000, 1, 0.005), BuildMethod::kIntersection);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> p(100000);
  for (auto& x : p) x = Eigen::Vector3d(u(rng), u(rng), u(rng));
  std::vector<Metric> out(p.size());
  for (auto _ : state) {
    cs.metric_at(p, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
  state.counters["leaves"] = static_cast<double>(cs.stats().leaves);
}
BENCHMARK(BM_AcsBatchedQuery)->Unit(benchmark::kMillisecond);

// Points near the refined surface (where a remesher asks), shuffled: the finest leaves.
void BM_AcsBatchedQueryNearSurface(benchmark::State& state) {
  OctreeControlSpace cs(kBox, params());
  cs.build(sphere_sources(20000, 1, 0.005), BuildMethod::kIntersection);
  std::vector<Eigen::Vector3d> p;
  for (const auto& s : sphere_sources(100000, 4, 0.005)) p.push_back(s.position);
  std::vector<Metric> out(p.size());
  for (auto _ : state) {
    cs.metric_at(p, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
}
BENCHMARK(BM_AcsBatchedQueryNearSurface)->Unit(benchmark::kMillisecond);

void BM_AcsBuildInt100k(benchmark::State& state) {
  const auto s = sphere_sources(100000, 3, 0.005);
  for (auto _ : state) {
    OctreeControlSpace cs(kBox, params());
    cs.build(s, BuildMethod::kIntersection);
    state.counters["leaves"] = static_cast<double>(cs.stats().leaves);
    state.counters["nodes"] = static_cast<double>(cs.stats().nodes);
    state.counters["MB"] = cs.stats().bytes / 1e6;
  }
}
BENCHMARK(BM_AcsBuildInt100k)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_AcsBuildAve100k(benchmark::State& state) {
  const auto s = sphere_sources(100000, 3, 0.005);
  for (auto _ : state) {
    OctreeControlSpace cs(kBox, params());
    cs.build(s, BuildMethod::kAverage);
    state.counters["leaves"] = static_cast<double>(cs.stats().leaves);
  }
}
BENCHMARK(BM_AcsBuildAve100k)->Unit(benchmark::kMillisecond)->Iterations(1);

// 1000 finer sources in a patch, into a live space built from 100k: update vs rebuild.
std::vector<MetricSource> patch() {
  std::vector<MetricSource> s = sphere_sources(1000, 5, 0.002);
  for (auto& x : s) {
    Eigen::Vector3d n = (x.position - Eigen::Vector3d::Constant(0.5)).normalized();
    n = (n + Eigen::Vector3d(2, 0, 0)).normalized();  // a cap around +x
    x.position = Eigen::Vector3d::Constant(0.5) + 0.35 * n;
  }
  return s;
}

void BM_AcsIncrementalUpdate1000(benchmark::State& state) {
  const auto base = sphere_sources(100000, 3, 0.005);
  const auto extra = patch();
  OctreeControlSpace live(kBox, params());
  live.build(base, BuildMethod::kIntersection);
  for (auto _ : state) {
    state.PauseTiming();
    OctreeControlSpace cs = live.clone();
    state.ResumeTiming();
    const auto r = cs.update(extra);
    state.PauseTiming();  // stats() walks every cell: not part of the update
    state.counters["touched"] = static_cast<double>(r.nodes_touched);
    state.counters["nodes"] = static_cast<double>(cs.stats().nodes);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_AcsIncrementalUpdate1000)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_AcsRebuildWith1000More(benchmark::State& state) {
  auto all = sphere_sources(100000, 3, 0.005);
  const auto extra = patch();
  all.insert(all.end(), extra.begin(), extra.end());
  for (auto _ : state) {
    OctreeControlSpace cs(kBox, params());
    const auto r = cs.build(all, BuildMethod::kIntersection);
    state.counters["touched"] = static_cast<double>(r.nodes_touched);
  }
}
BENCHMARK(BM_AcsRebuildWith1000More)->Unit(benchmark::kMillisecond)->Iterations(1);

// What an adaptive simulation asks for: where its error estimate is high (a region of the
// surface), the current field refined by a factor of 2, keeping its anisotropy. The 1000
// sources are the points of a denser sphere sampling nearest to +x.
std::vector<MetricSource> refine_region(const OctreeControlSpace& live) {
  std::vector<MetricSource> s = sphere_sources(100000, 9, 0.005);
  const Eigen::Vector3d pole(0.85, 0.5, 0.5);
  std::nth_element(s.begin(), s.begin() + 1000, s.end(), [&](const auto& a, const auto& b) {
    return (a.position - pole).squaredNorm() < (b.position - pole).squaredNorm();
  });
  s.resize(1000);
  for (auto& x : s) x.metric = Metric::from_length_form(0.5 * live.length_form_at(x.position));
  return s;
}

void BM_AcsIncrementalRefine1000(benchmark::State& state) {
  OctreeControlSpace live(kBox, params());
  live.build(sphere_sources(100000, 3, 0.005), BuildMethod::kIntersection);
  const auto extra = refine_region(live);
  for (auto _ : state) {
    state.PauseTiming();
    OctreeControlSpace cs = live.clone();
    state.ResumeTiming();
    const auto r = cs.update(extra);
    state.PauseTiming();
    state.counters["changed"] = static_cast<double>(r.nodes_changed);
    state.counters["touched"] = static_cast<double>(r.nodes_touched);
    state.counters["nodes"] = static_cast<double>(cs.stats().nodes);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_AcsIncrementalRefine1000)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_AcsRebuildWith1000Refine(benchmark::State& state) {
  auto all = sphere_sources(100000, 3, 0.005);
  OctreeControlSpace live(kBox, params());
  live.build(all, BuildMethod::kIntersection);
  const auto extra = refine_region(live);
  all.insert(all.end(), extra.begin(), extra.end());
  for (auto _ : state) {
    OctreeControlSpace cs(kBox, params());
    benchmark::DoNotOptimize(cs.build(all, BuildMethod::kIntersection));
  }
}
BENCHMARK(BM_AcsRebuildWith1000Refine)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
