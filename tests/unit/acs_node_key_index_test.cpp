#include "acs/node_key_index.hpp"

#include <gtest/gtest.h>

#include "acs/octree_data.hpp"

namespace acsmesh::acs {
namespace {

TEST(AcsNodeKeyIndex, FindsEveryStoredKeyAcrossGrowthAndNoOther) {
  NodeKeyIndex index;
  EXPECT_EQ(index.find(pack_key(0, 0, 0)), -1);
  // A lattice block, as splits create them: keys differ in a few low bits of each field.
  std::int32_t n = 0;
  for (std::uint32_t z = 0; z < 20; ++z) {
    for (std::uint32_t y = 0; y < 20; ++y) {
      for (std::uint32_t x = 0; x < 40; x += 2) index.insert(pack_key(x, y, z), n++);
    }
  }
  EXPECT_EQ(index.size(), 8000u);
  n = 0;
  for (std::uint32_t z = 0; z < 20; ++z) {
    for (std::uint32_t y = 0; y < 20; ++y) {
      for (std::uint32_t x = 0; x < 40; x += 2) {
        ASSERT_EQ(index.find(pack_key(x, y, z)), n++);
        ASSERT_EQ(index.find(pack_key(x + 1, y, z)), -1);  // odd x were never stored
      }
    }
  }
  // The largest lattice coordinates use all 63 key bits.
  constexpr std::uint32_t top = (1u << kLatticeBits) - 1;
  EXPECT_EQ(index.find(pack_key(top, top, top)), -1);
  index.insert(pack_key(top, top, top), 7);
  EXPECT_EQ(index.find(pack_key(top, top, top)), 7);
  index.clear();
  EXPECT_EQ(index.size(), 0u);
  EXPECT_EQ(index.find(pack_key(2, 3, 4)), -1);
  index.insert(pack_key(2, 3, 4), 1);
  EXPECT_EQ(index.find(pack_key(2, 3, 4)), 1);
}

}  // namespace
}  // namespace acsmesh::acs
