// measure_quality on a ~100k-triangle surface against a slightly displaced copy (the cost the
// remesh command pays for its report: two BVHs, 2 × 100 000 samples plus vertices).
#include "acsmesh/quality_report.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

namespace {

// n×n quads of a torus, split in two; `ripple` displaces it radially.
acsmesh::TriMesh torus(int n, double ripple) {
  acsmesh::TriMesh m;
  std::vector<acsmesh::TriMesh::VertexHandle> v;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double u = 2 * std::numbers::pi * i / n, w = 2 * std::numbers::pi * j / n;
      const double r = 0.7 + ripple * std::sin(7 * u) * std::cos(5 * w);
      v.push_back(m.add_vertex({(2 + r * std::cos(w)) * std::cos(u),
                                (2 + r * std::cos(w)) * std::sin(u), r * std::sin(w)}));
    }
  }
  const auto id = [&](int i, int j) { return v[(i % n) * n + (j % n)]; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return m;
}

void BM_MeasureQuality(benchmark::State& state) {
  const acsmesh::TriMesh input = torus(224, 0.0), result = torus(160, 0.01);
  for (auto _ : state) {
    benchmark::DoNotOptimize(acsmesh::measure_quality(result, input, nullptr).hausdorff);
  }
}
BENCHMARK(BM_MeasureQuality)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
