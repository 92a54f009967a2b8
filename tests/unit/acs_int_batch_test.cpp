#include "acsmesh/control_space_io.hpp"
#include "acsmesh/input_error.hpp"
#include "acsmesh/octree_control_space.hpp"

#include "acs_test_support.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <limits>
#include <span>
#include <vector>

namespace acsmesh {
namespace {

// Sources are prepared in parallel chunks of 4096 but inserted in their order: the tree and
// every tensor must not depend on the thread count or on where chunks begin.
TEST(AcsIntBatch, SameBytesForAnyThreadCountAndAsOneSourceAtATime) {
  const std::vector<MetricSource> sources = testing::sphere_sources(9000, 11, 0.01);
  const auto build_with = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    OctreeControlSpace cs(testing::unit_box(), testing::test_parameters());
    cs.build(sources, BuildMethod::kIntersection);
    return serialize_control_space(cs);
  };
  const std::vector<std::uint8_t> one = build_with(1);
  EXPECT_EQ(one, build_with(2));
  EXPECT_EQ(one, build_with(4));

  OctreeControlSpace batch(testing::unit_box(), testing::test_parameters());
  batch.update(sources, false);
  OctreeControlSpace single(testing::unit_box(), testing::test_parameters());
  for (const MetricSource& s : sources) single.update({&s, 1}, false);
  EXPECT_EQ(serialize_control_space(batch), serialize_control_space(single));
}

// A build fed piece by piece (the pipeline inserts sources while later ones are still being
// fitted): the same bytes as build() once smoothed, and each piece is validated.
TEST(AcsIntBatch, InsertedInPiecesThenSmoothedGivesTheBuildsBytes) {
  const std::vector<MetricSource> sources = testing::sphere_sources(9000, 11, 0.01);
  OctreeControlSpace whole(testing::unit_box(), testing::test_parameters());
  whole.build(sources, BuildMethod::kIntersection);
  OctreeControlSpace pieces(testing::unit_box(), testing::test_parameters());
  const std::span<const MetricSource> all(sources);
  std::size_t begin = 0;
  for (std::size_t size : {std::size_t{1}, std::size_t{7}, std::size_t{1000}, std::size_t{4096}}) {
    pieces.insert_unsmoothed(all.subspan(begin, size));
    begin += size;
  }
  pieces.insert_unsmoothed(all.subspan(begin));
  EXPECT_NE(serialize_control_space(whole), serialize_control_space(pieces));  // not smoothed yet
  pieces.smooth();
  EXPECT_EQ(serialize_control_space(whole), serialize_control_space(pieces));

  std::vector<MetricSource> bad(sources.begin(), sources.begin() + 3);
  bad[2].position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(pieces.insert_unsmoothed(bad), InputError);
}

}  // namespace
}  // namespace acsmesh
