#pragma once
// The shape of a tree that splits `count` items at the median (left floor(count/2), right the
// rest) until at most `leaf_size` remain: how many nodes it has. Knowing a subtree's size
// before building it lets the subtrees of a depth-first layout be built in parallel, each
// straight into its own place.

#include <cstdint>

namespace acsmesh {

// At depth d the counts are floor(c/2^d) or that + 1 (c mod 2^d of them). With d the first
// depth where all are ≤ leaf_size, the nodes at depth d−1 either split in two (count >
// leaf_size) or are leaves already (count = leaf_size, beside the leaf_size + 1 ones).
inline std::uint64_t median_split_tree_nodes(std::uint64_t count, std::uint64_t leaf_size) {
  if (count <= leaf_size) return 1;
  int d = 1;
  while (((count + (std::uint64_t{1} << d) - 1) >> d) > leaf_size) ++d;
  const std::uint64_t above = std::uint64_t{1} << (d - 1);  // nodes at depth d − 1
  const std::uint64_t q = count >> (d - 1), r = count & (above - 1);
  const std::uint64_t leaves = q > leaf_size ? 2 * above : above + r;
  return 2 * leaves - 1;
}

}  // namespace acsmesh
