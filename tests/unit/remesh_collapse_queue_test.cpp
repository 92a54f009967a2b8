// The collapse queue keeps lengths as floats but sorts by the exact lengths: the sweep's order
// is the one of sorting (double length, index) pairs.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "remesh/collapse_queue.hpp"

namespace acsmesh {
namespace {

using remesh_ops::QueuedEdge;

TEST(CollapseQueue, SortsByExactLengthThenIndexThroughFloatTies) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> length(0.05, 0.68);
  std::vector<double> lengths;
  for (int i = 0; i < 20000; ++i) {
    const double l = length(rng);
    lengths.push_back(l);
    // Runs that round to one float: a few ulps of the double apart, and exact duplicates
    // (those go by index), with the longer ones at the lower indices.
    if (i % 4 == 0) {
      lengths.push_back(l);
      lengths.push_back(std::nextafter(l, 1.0));
      lengths.push_back(l - 4 * std::numeric_limits<double>::epsilon() * l);
      std::swap(lengths[lengths.size() - 4], lengths[lengths.size() - 2]);
    }
  }
  std::vector<QueuedEdge> queue;
  std::vector<std::pair<double, int>> expected;
  for (int e = 0; e < static_cast<int>(lengths.size()); ++e) {
    queue.push_back({static_cast<float>(lengths[e]), e});
    expected.emplace_back(lengths[e], e);
  }
  std::sort(expected.begin(), expected.end());
  std::size_t ties = 0;
  int asked = 0;
  remesh_ops::sort_by_length(queue, [&](int e) {
    ++asked;
    return lengths[e];
  });
  ASSERT_EQ(queue.size(), expected.size());
  for (std::size_t i = 0; i < queue.size(); ++i) {
    ASSERT_EQ(queue[i].edge, expected[i].second) << "position " << i;
    ties += i > 0 && queue[i].length == queue[i - 1].length;
  }
  EXPECT_GT(ties, 10000u);  // the float order alone would have had these to settle by index
  EXPECT_LT(asked, static_cast<int>(queue.size()));  // exact lengths only for the ties
}

}  // namespace
}  // namespace acsmesh
