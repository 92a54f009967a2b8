// When the remeshing loop stops: converged, or split/collapse counts that stopped falling.

#include <gtest/gtest.h>

#include "remesh/loop_convergence.hpp"

namespace acsmesh {
namespace {

using remesh_ops::LoopConvergence;

TEST(LoopConvergence, StopsWhenAlmostNoEdgeChanges) {
  LoopConvergence c;
  EXPECT_FALSE(c.done_after(5000, 40000));
  EXPECT_TRUE(c.done_after(40, 40000));  // 0.1 % of the edges
}

TEST(LoopConvergence, KeepsGoingWhileTheCountFalls) {
  LoopConvergence c;
  // camelhead's counts at --hausdorff 1e-3: each pass removes a third or more.
  EXPECT_FALSE(c.done_after(12518, 41830));
  EXPECT_FALSE(c.done_after(3896, 46372));
  EXPECT_FALSE(c.done_after(374, 46240));
  EXPECT_FALSE(c.done_after(176, 46222));
  EXPECT_FALSE(c.done_after(114, 46156));
  // 85 after 114 still falls by a quarter; 86 after 85 oscillates.
  EXPECT_FALSE(c.done_after(85, 46135));
  EXPECT_TRUE(c.done_after(86, 46123));
}

TEST(LoopConvergence, AStallOnManyEdgesIsNotConvergence) {
  LoopConvergence c;
  EXPECT_FALSE(c.done_after(1000, 100000));
  EXPECT_FALSE(c.done_after(990, 100000));  // stalled, but 1 % of the edges still change
  LoopConvergence d;
  EXPECT_FALSE(d.done_after(300, 100000));
  EXPECT_TRUE(d.done_after(290, 100000));  // stalled at 0.29 %
}

TEST(LoopConvergence, TheFirstPassCannotStall) {
  LoopConvergence c;
  EXPECT_FALSE(c.done_after(200, 100000));  // 0.2 %: no previous pass to compare with
}

}  // namespace
}  // namespace acsmesh
