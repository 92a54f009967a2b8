// TriangleBvh build and closest-point query throughput on a ~100k-triangle bumpy torus.
#include "acsmesh/triangle_bvh.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace {

struct Surface {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Eigen::Vector3d> near, far;  // within ~0.02 of the surface; anywhere in the box
};

// n×n quads split in two (2n² triangles) on a torus with a ripple, so boxes overlap unevenly.
const Surface& surface() {
  static const Surface s = [] {
    constexpr int n = 224;  // 100 352 triangles
    Surface out;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / n;
        const double r = 0.7 + 0.05 * std::sin(7 * u) * std::cos(5 * v);
        out.points.emplace_back((2 + r * std::cos(v)) * std::cos(u),
                                (2 + r * std::cos(v)) * std::sin(u), r * std::sin(v));
      }
    }
    const auto id = [&](int i, int j) { return std::uint32_t((i % n) * n + (j % n)); };
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        out.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        out.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
    // Queries near the surface (as the remesher and the Hausdorff sampler ask) and in the box.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> d(-3.2, 3.2);
    std::normal_distribution<double> g(0, 0.02);
    for (int k = 0; k < 4096; ++k) {
      out.far.emplace_back(d(rng), d(rng), 0.3 * d(rng));
      const auto& p = out.points[(k * 7919) % out.points.size()];
      out.near.push_back(p + Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
    return out;
  }();
  return s;
}

void BM_TriangleBvhBuild(benchmark::State& state) {
  const Surface& s = surface();
  for (auto _ : state) {
    acsmesh::TriangleBvh bvh(s.points, s.triangles);
    benchmark::DoNotOptimize(bvh.node_count());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.triangles.size()));
}
BENCHMARK(BM_TriangleBvhBuild)->Unit(benchmark::kMillisecond);

// Arg 0: queries near the surface (projection, Hausdorff samples); 1: anywhere in the box.
void BM_TriangleBvhQuery(benchmark::State& state) {
  const Surface& s = surface();
  const acsmesh::TriangleBvh bvh(s.points, s.triangles);
  const auto& queries = state.range(0) == 0 ? s.near : s.far;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bvh.closest_point(queries[i++ & 4095]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TriangleBvhQuery)->Arg(0)->Arg(1);

// "Is there a triangle within r of each near query?", as the far-input refinement asks of
// every input vertex (r = 0.03, a hair over the queries' spread: most answer yes). Arg 0:
// closest_point_within, which finds the closest such triangle; 1: any_within, which stops at
// the first.
void BM_TriangleBvhWithin(benchmark::State& state) {
  const Surface& s = surface();
  const acsmesh::TriangleBvh bvh(s.points, s.triangles);
  constexpr double r2 = 0.03 * 0.03;
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& q = s.near[i++ & 4095];
    if (state.range(0) == 0) {
      acsmesh::SurfacePoint out;
      benchmark::DoNotOptimize(bvh.closest_point_within(q, r2, out));
    } else {
      benchmark::DoNotOptimize(bvh.any_within(q, r2));
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TriangleBvhWithin)->Arg(0)->Arg(1);

}  // namespace
