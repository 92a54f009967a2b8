// Edge collapse on a large queue: the verdicts judged ahead in parallel batches must give the
// mesh that judging every collapse in turn gives. A wavy plate with jittered vertices, much
// finer than its control space, puts nearly every edge in the queue, in an order that mixes
// far-apart edges (verdicts that still hold) with neighbours (verdicts a collapse made stale).

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>

#include "remesh/remesh_state.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

PolygonSoup jittered_wavy_plate(int n) {
  PolygonSoup soup = testing::flat_grid_plate(n, 1.0 / n);
  std::uint32_t state = 12345;
  auto jitter = [&] {  // a small LCG: the same plate on every platform
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / (1u << 24) - 0.5) * 0.3 / n;
  };
  for (Eigen::Vector3d& p : soup.points) {
    if (p.x() > 0 && p.x() < 1) p.x() += jitter();
    if (p.y() > 0 && p.y() < 1) p.y() += jitter();
    p.z() = 0.05 * std::sin(6.0 * p.x()) * std::cos(5.0 * p.y());
  }
  return soup;
}

struct CollapseRun {
  std::size_t collapses = 0;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> faces;
};

CollapseRun collapse_once(bool ahead, int threads, double hausdorff) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  testing::RemeshPipeline p = testing::uniform_pipeline(jittered_wavy_plate(90), 0.08);
  RemeshParameters params;
  params.hausdorff_tolerance = hausdorff;
  remesh_ops::RemeshState s(p.triangles.mesh, *p.reference, *p.cs, params);
  remesh_ops::initialise_from_start(s, p.triangles);
  s.judge_collapses_ahead = ahead;
  CollapseRun r;
  r.collapses = remesh_ops::collapse_short_edges(s);
  s.compact();
  for (auto v : s.mesh.vertices()) r.points.push_back(s.pos(v));
  for (auto f : s.mesh.faces()) {
    std::array<int, 3> ids{};
    int k = 0;
    for (auto v : s.mesh.fv_range(f)) ids[k++] = v.idx();
    r.faces.push_back(ids);
  }
  return r;
}

void expect_same(const CollapseRun& a, const CollapseRun& b) {
  EXPECT_EQ(a.collapses, b.collapses);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i], b.points[i]) << "vertex " << i;
  }
  EXPECT_EQ(a.faces, b.faces);
}

TEST(RemeshCollapse, JudgingAheadGivesTheMeshOfJudgingInTurn) {
  // 16 200 triangles, ~24 000 edges of 1/90 against a size of 0.08: the queue is large.
  const CollapseRun in_turn = collapse_once(false, 1, 0.0);
  ASSERT_GT(in_turn.collapses, 3000u);
  expect_same(collapse_once(true, 2, 0.0), in_turn);
  expect_same(collapse_once(true, 1, 0.0), in_turn);
}

TEST(RemeshCollapse, JudgingAheadKeepsTheHausdorffGuardsAnswers) {
  // A tolerance below the waves' sagitta at the collapsed sizes: the guard refuses some.
  const CollapseRun unguarded = collapse_once(false, 1, 0.0);
  const CollapseRun in_turn = collapse_once(false, 1, 1e-3);
  ASSERT_LT(in_turn.collapses, unguarded.collapses);
  expect_same(collapse_once(true, 2, 1e-3), in_turn);
}

}  // namespace
}  // namespace acsmesh
