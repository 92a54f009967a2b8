// Edge flips on a large mesh: the tests judged ahead in parallel batches must give the flips
// of testing every edge in turn. The jittered wavy plate's start mesh has ~24 000 edges (above
// the batch threshold), many of them worth flipping, next to each other within one batch.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "remesh/remesh_state.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

struct FlipRun {
  std::size_t flips = 0;
  testing::MeshSnapshot mesh;
};

// Flips alone, on the start mesh, then again after one collapse sweep (settled edges from
// the first call are skipped in the second).
FlipRun flip_twice(bool ahead, int threads, double hausdorff) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  testing::RemeshPipeline p = testing::uniform_pipeline(testing::jittered_wavy_plate(90), 0.08);
  RemeshParameters params;
  params.hausdorff_tolerance = hausdorff;
  remesh_ops::RemeshState s(p.triangles.mesh, *p.reference, *p.cs, params);
  remesh_ops::initialise_from_start(s, p.triangles);
  s.judge_ahead = ahead;
  FlipRun r;
  r.flips = remesh_ops::flip_edges(s);
  s.judge_ahead = false;  // the collapses in turn: only the flips are compared
  remesh_ops::collapse_short_edges(s);
  s.judge_ahead = ahead;
  r.flips += remesh_ops::flip_edges(s);
  s.compact();
  r.mesh = testing::snapshot(s.mesh);
  return r;
}

void expect_same(const FlipRun& a, const FlipRun& b) {
  EXPECT_EQ(a.flips, b.flips);
  testing::expect_same_mesh(a.mesh, b.mesh);
}

TEST(RemeshFlip, JudgingAheadGivesTheMeshOfJudgingInTurn) {
  const FlipRun in_turn = flip_twice(false, 1, 0.0);
  ASSERT_GT(in_turn.flips, 1000u);
  expect_same(flip_twice(true, 2, 0.0), in_turn);
  expect_same(flip_twice(true, 1, 0.0), in_turn);
}

TEST(RemeshFlip, JudgingAheadKeepsTheHausdorffGuardsAnswers) {
  // A tolerance below the waves' sagitta at these sizes: the guard changes the outcome.
  const FlipRun in_turn = flip_twice(false, 1, 1e-4);
  ASSERT_NE(in_turn.flips, flip_twice(false, 1, 0.0).flips);
  ASSERT_GT(in_turn.flips, 1000u);
  expect_same(flip_twice(true, 2, 1e-4), in_turn);
}

}  // namespace
}  // namespace acsmesh
