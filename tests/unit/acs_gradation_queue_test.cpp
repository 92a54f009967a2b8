#include "acs/gradation_queue.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <queue>
#include <random>
#include <vector>

namespace acsmesh::acs {
namespace {

// Smoothing must pop in exactly the order one heap of all entries would: random seeds with
// repeated keys, interleaved with pushes smaller and larger than the seeds left.
TEST(AcsGradationQueue, PopsInTheOrderOfOneHeapOfEverything) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> key(0, 50);  // few keys: many ties, broken by node
  std::uniform_int_distribution<std::int32_t> node(0, 30);
  using Entry = GradationQueue::Entry;
  std::vector<Entry> seeds;
  for (int i = 0; i < 500; ++i) seeds.emplace_back(0.1 * key(rng), node(rng));
  GradationQueue queue(seeds);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> reference(std::greater<>(),
                                                                           seeds);
  int pops = 0;
  while (!reference.empty()) {
    ASSERT_FALSE(queue.empty());
    const Entry expected = reference.top();
    reference.pop();
    ASSERT_EQ(queue.pop(), expected) << "pop " << pops;
    ++pops;
    if (pops % 3 == 0 && pops < 1500) {
      // A bounded neighbour: its key may be below or above what is left.
      const Entry e(expected.first + 0.1 * (key(rng) - 10), node(rng));
      queue.push(e.first, e.second);
      reference.push(e);
    }
  }
  EXPECT_TRUE(queue.empty());
  EXPECT_GT(pops, 500);
}

}  // namespace
}  // namespace acsmesh::acs
