// Edge flips on a large mesh: the tests judged ahead in parallel batches must give the flips
// of testing every edge in turn. The jittered wavy plate's start mesh has ~24 000 edges (above
// the batch threshold), many of them worth flipping, next to each other within one batch.

#include <gtest/gtest.h>

#include "remesh_plate_run.hpp"

namespace acsmesh {
namespace {

// Flips alone, on the start mesh, then again after one collapse sweep (settled edges from
// the first call are skipped in the second).
testing::OperatorRun flip_twice(bool ahead, int threads, double hausdorff) {
  return testing::run_on_wavy_plate(threads, hausdorff, [ahead](remesh_ops::RemeshState& s) {
    s.judge_ahead = ahead;
    std::size_t flips = remesh_ops::flip_edges(s);
    s.judge_ahead = false;  // the collapses in turn: only the flips are compared
    remesh_ops::collapse_short_edges(s);
    s.judge_ahead = ahead;
    return flips + remesh_ops::flip_edges(s);
  });
}

TEST(RemeshFlip, JudgingAheadGivesTheMeshOfJudgingInTurn) {
  const testing::OperatorRun in_turn = flip_twice(false, 1, 0.0);
  ASSERT_GT(in_turn.count, 1000u);
  testing::expect_same_run(flip_twice(true, 2, 0.0), in_turn);
  testing::expect_same_run(flip_twice(true, 1, 0.0), in_turn);
}

TEST(RemeshFlip, JudgingAheadKeepsTheHausdorffGuardsAnswers) {
  // A tolerance below the waves' sagitta at these sizes: the guard changes the outcome.
  const testing::OperatorRun in_turn = flip_twice(false, 1, 1e-4);
  ASSERT_NE(in_turn.count, flip_twice(false, 1, 0.0).count);
  ASSERT_GT(in_turn.count, 1000u);
  testing::expect_same_run(flip_twice(true, 2, 1e-4), in_turn);
}

}  // namespace
}  // namespace acsmesh
