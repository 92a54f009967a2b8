// Edge flips on a large sweep: the tests made ahead in parallel batches must give the mesh that
// testing every edge in turn gives. A jittered plate whose grid diagonals all lean one way has
// valences of 4 and 8 and uneven triangles everywhere, so thousands of edges flip, next to
// each other (tests a flip made stale) and far apart (tests that still hold).

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>

#include "remesh/remesh_state.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

PolygonSoup jittered_plate(int n) {
  PolygonSoup soup = testing::flat_grid_plate(n, 1.0 / n);
  std::uint32_t state = 777;
  auto jitter = [&] {  // a small LCG: the same plate on every platform
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / (1u << 24) - 0.5) * 0.4 / n;
  };
  for (Eigen::Vector3d& p : soup.points) {
    if (p.x() > 0 && p.x() < 1) p.x() += jitter();
    if (p.y() > 0 && p.y() < 1) p.y() += jitter();
    p.z() = 0.03 * std::sin(5.0 * p.x()) * std::cos(4.0 * p.y());
  }
  return soup;
}

struct FlipRun {
  std::size_t flips = 0;
  std::vector<std::array<int, 3>> faces;
};

FlipRun flip_once(bool ahead, int threads, double hausdorff) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  testing::RemeshPipeline p = testing::uniform_pipeline(jittered_plate(80), 1.0 / 80);
  RemeshParameters params;
  params.hausdorff_tolerance = hausdorff;
  remesh_ops::RemeshState s(p.triangles.mesh, *p.reference, *p.cs, params);
  remesh_ops::initialise_from_start(s, p.triangles);
  s.judge_ahead = ahead;
  FlipRun r;
  r.flips = remesh_ops::flip_edges(s);
  for (auto f : s.mesh.faces()) {
    std::array<int, 3> ids{};
    int k = 0;
    for (auto v : s.mesh.fv_range(f)) ids[k++] = v.idx();
    r.faces.push_back(ids);
  }
  return r;
}

void expect_same(const FlipRun& a, const FlipRun& b) {
  EXPECT_EQ(a.flips, b.flips);
  EXPECT_EQ(a.faces, b.faces);
}

TEST(RemeshFlip, TestingAheadGivesTheMeshOfTestingInTurn) {
  // 12 800 triangles, ~19 000 edges: large enough for batches.
  const FlipRun in_turn = flip_once(false, 1, 0.0);
  ASSERT_GT(in_turn.flips, 2000u);
  expect_same(flip_once(true, 2, 0.0), in_turn);
  expect_same(flip_once(true, 1, 0.0), in_turn);
}

TEST(RemeshFlip, TestingAheadKeepsTheHausdorffGuardsAnswers) {
  const FlipRun in_turn = flip_once(false, 1, 2e-4);
  ASSERT_GT(in_turn.flips, 1000u);
  expect_same(flip_once(true, 2, 2e-4), in_turn);
}

}  // namespace
}  // namespace acsmesh
