// When the remeshing loop stops: converged, or split/collapse counts that stopped falling.

#include <gtest/gtest.h>

#include "remesh/loop_convergence.hpp"

namespace acsmesh {
namespace {

using remesh_ops::LoopConvergence;

TEST(LoopConvergence, StopsWhenAlmostNoEdgeChanges) {
  LoopConvergence c;
  EXPECT_FALSE(c.done_after(5000, 40000));
  EXPECT_TRUE(c.done_after(80, 40000));  // 0.2 % of the edges
  LoopConvergence d;
  EXPECT_FALSE(d.done_after(81, 40000));
}

TEST(LoopConvergence, KeepsGoingWhileTheCountFalls) {
  LoopConvergence c;
  // camelhead's counts at --hausdorff 1e-3: each pass removes half or more, until 0.1 %.
  EXPECT_FALSE(c.done_after(9042, 27244));
  EXPECT_FALSE(c.done_after(1077, 27211));
  EXPECT_FALSE(c.done_after(137, 27094));
  EXPECT_FALSE(c.done_after(62, 27070));  // 0.23 %
  EXPECT_TRUE(c.done_after(28, 27064));
  // Above 0.2 % a count that falls by a tenth goes on; one that does not has stalled.
  LoopConvergence d;
  EXPECT_FALSE(d.done_after(114, 46156));
  EXPECT_FALSE(d.done_after(100, 46135));
  EXPECT_TRUE(d.done_after(101, 46123));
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
  EXPECT_FALSE(c.done_after(300, 100000));  // 0.3 %: no previous pass to compare with
}

}  // namespace
}  // namespace acsmesh
