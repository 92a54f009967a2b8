#include "acsmesh/octree_control_space.hpp"

#include "acsmesh/input_error.hpp"
#include "acsmesh/metric_intersection.hpp"
#include "acsmesh/metric_length.hpp"
#include "acsmesh/metric_nonconformity.hpp"
#include "acs_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <unordered_map>

namespace acsmesh {
namespace {

using testing::rel_diff;
using testing::sphere_sources;
using testing::unit_box;

ControlSpaceParameters params(double h_max = 0.2) {
  ControlSpaceParameters p;
  p.h_max = h_max;
  p.h_min = 1e-4;
  return p;
}

TEST(AcsOctree, RootGridIsNearCubicAndAboutAHundredCells) {
  OctreeControlSpace cube(unit_box(), params());
  const auto n = cube.root_grid();
  EXPECT_EQ(n[0], n[1]);
  EXPECT_EQ(n[1], n[2]);
  EXPECT_NEAR(n[0] * n[1] * n[2], 100, 40);
  // A flat box: z gets one cell, x:y = 4:1.
  OctreeControlSpace flat(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(4, 1, 0.01)),
                          params());
  const auto f = flat.root_grid();
  EXPECT_EQ(f[2], 1);
  EXPECT_NEAR(double(f[0]) / f[1], 4.0, 0.6);
  for (int k = 0; k < 3; ++k) EXPECT_LE(f[k], 32);
}

TEST(AcsOctree, MaximumMetricEverywhereWithoutSources) {
  OctreeControlSpace cs(unit_box(), params());
  cs.build({}, BuildMethod::kIntersection);
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d t = cs.length_form_at(testing::random_point(rng, cs.box()));
    EXPECT_LE(rel_diff(t, 0.2 * Eigen::Matrix3d::Identity()), 1e-15);
  }
}

TEST(AcsOctree, ConstantAnisotropicFieldIsReproduced) {
  // Identical sources everywhere (AVE): every node is a mean of equal tensors, so the field is
  // that tensor up to rounding, in every leaf and after gradation (nothing to grade).
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  const Metric m = Metric::from_sizes(0.02, 0.04, 0.08, r);
  std::vector<MetricSource> s;
  std::mt19937_64 rng(2);
  for (int i = 0; i < 1500; ++i) s.push_back({testing::random_point(rng, unit_box()), m});
  for (BuildMethod method : {BuildMethod::kAverage, BuildMethod::kIntersection}) {
    OctreeControlSpace cs(unit_box(), params());
    cs.build(s, method);
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d p = s[i].position;
      if (method == BuildMethod::kAverage) {
        EXPECT_LE(rel_diff(cs.length_form_at(p), m.length_form()), 1e-12) << i;
      } else {
        // INT: h_max ∩ m = m at the nodes the sources reached; gradation fills the rest from m.
        EXPECT_LE(nonconformity_length_form(cs.metric_at(p), m), 1e-9) << i;
      }
    }
  }
}

TEST(AcsOctree, SmallSourceRefinesOnlyNearItAndFarFieldStaysMaximal) {
  OctreeControlSpace cs(unit_box(), params(0.1));
  const std::size_t before = cs.stats().leaves;
  const Eigen::Vector3d p(0.31, 0.42, 0.53);
  const MetricSource s{p, Metric::isotropic(0.002)};
  cs.build(std::span(&s, 1), BuildMethod::kIntersection);
  const ControlSpaceStats st = cs.stats();
  EXPECT_GT(st.leaves, before);
  EXPECT_TRUE(cs.is_balanced());
  // Leaves far from the source stay coarse: 2:1 balance allows one level per neighbour ring.
  cs.for_each_leaf([&](const ControlSpaceLeaf& l) {
    const double dist = l.box.exteriorDistance(p);
    if (dist > 0.25) {
      EXPECT_LE(l.depth, 1) << dist;
    }
  });
  // Near the source the size is the source's; far away it is graded back up to h_max.
  EXPECT_NEAR(cs.metric_at(p).sizes()(2), 0.002, 1e-12);
  const Eigen::Vector3d far(0.95, 0.95, 0.95);
  EXPECT_NEAR(cs.metric_at(far).sizes()(0), 0.1, 1e-12);
  // Graded in between: size grows at most by ln β_edge per unit length from the source.
  const double lnb = std::log(edge_gradation_ratio(cs.parameters()));
  const Eigen::Vector3d mid = p + Eigen::Vector3d(0.05, 0, 0);
  const double hmid = cs.metric_at(mid).sizes()(0);
  // The source lands on the corners of a leaf of side <= 2·0.002 around p; the lattice path
  // from those corners is at most 3 such sides longer than the straight one.
  EXPECT_LE(hmid, 0.002 + lnb * (0.05 + 3 * 0.004));
  EXPECT_GT(hmid, 0.002);
}

TEST(AcsOctree, UpdateAtASourceGivesTheSourceIntersectedWithThePreviousField) {
  // Previous field: graded around a first source; the second source sits where it varies.
  OctreeControlSpace cs(unit_box(), params());
  const MetricSource a{Eigen::Vector3d(0.4, 0.5, 0.5), Metric::isotropic(0.003)};
  cs.build(std::span(&a, 1), BuildMethod::kIntersection);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 1, 1).normalized()).matrix();
  double worst = 0.0;
  std::mt19937_64 rng(5);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p = testing::random_point(rng, Eigen::AlignedBox3d(
        Eigen::Vector3d(0.42, 0.4, 0.4), Eigen::Vector3d(0.6, 0.6, 0.6)));
    OctreeControlSpace c2 = cs.clone();
    const Metric prev = c2.metric_at(p);
    const MetricSource b{p, Metric::from_sizes(0.004, 0.01, 0.03, r)};
    c2.update(std::span(&b, 1), /*smooth=*/false);
    const Metric want = intersect(prev, b.metric);
    const Metric got = c2.metric_at(p);
    worst = std::max(worst, nonconformity_length_form(got, want));
    // It never asks for more than the source allows (T_got ≼ T_source in every direction).
    const Eigen::Vector3d e = got.frame().directions.col(2);
    EXPECT_LE(directional_size(got, e), directional_size(b.metric, e) * (1 + 1e-9));
  }
  // The stated tolerance (docs/control-space.md): δ_T(query, s ∩ previous) <= 0.05.
  EXPECT_LE(worst, 0.05);
  RecordProperty("worst_delta_at_source", std::to_string(worst));
}

TEST(AcsOctree, StaysBalancedAfterRandomInsertions) {
  OctreeControlSpace cs(unit_box(), params());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<> h(1e-3, 5e-2);
  for (int round = 0; round < 5; ++round) {
    std::vector<MetricSource> s;
    for (int i = 0; i < 60; ++i) {
      s.push_back({testing::random_point(rng, unit_box()), Metric::isotropic(h(rng))});
    }
    cs.update(s);
    EXPECT_TRUE(cs.is_balanced()) << "round " << round;
  }
  EXPECT_GT(cs.stats().max_depth, 4);
}

TEST(AcsOctree, FieldIsContinuousAcrossFacesBetweenLevels) {
  OctreeControlSpace cs(unit_box(), params());
  const auto s = sphere_sources(400, 11, 0.01);
  cs.build(s, BuildMethod::kIntersection);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<> u(0.0, 1.0);
  int hanging_faces = 0;
  double worst = 0.0;
  std::unordered_map<std::int64_t, int> depth;
  cs.for_each_leaf([&](const ControlSpaceLeaf& l) { depth[l.id] = l.depth; });
  cs.for_each_leaf([&](const ControlSpaceLeaf& l) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        Eigen::Vector3d p;
        for (int k = 0; k < 3; ++k) p(k) = l.box.min()(k) + u(rng) * l.box.sizes()(k);
        p(axis) = side ? l.box.max()(axis) : l.box.min()(axis);
        Eigen::Vector3d out = p;
        out(axis) += (side ? 1e-3 : -1e-3) * l.box.sizes()(axis);
        if (!cs.box().contains(out)) continue;
        const std::int64_t nb = cs.leaf_at(out);
        if (nb == l.id) continue;
        const Eigen::Matrix3d ta = cs.length_form_in_leaf(l.id, p);
        const Eigen::Matrix3d tb = cs.length_form_in_leaf(nb, p);
        worst = std::max(worst, rel_diff(ta, tb));
        if (depth.at(nb) != l.depth) ++hanging_faces;
      }
    }
  });
  EXPECT_GT(hanging_faces, 100);
  EXPECT_LE(worst, 1e-12);
}

TEST(AcsOctree, BatchedQueryEqualsSingleQueries) {
  OctreeControlSpace cs(unit_box(), params());
  cs.build(sphere_sources(300, 3, 0.01), BuildMethod::kAverage);
  std::mt19937_64 rng(17);
  std::vector<Eigen::Vector3d> p(2000);
  for (auto& x : p) x = testing::random_point(rng, Eigen::AlignedBox3d(
                          Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(1.5)));
  for (InterpolationMode mode : {InterpolationMode::kLinear, InterpolationMode::kLogEuclidean}) {
    std::vector<Metric> out(p.size());
    cs.metric_at(p, out, mode);
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(out[i], cs.metric_at(p[i], mode)) << i;
  }
  std::vector<Metric> wrong(3);
  EXPECT_THROW(cs.metric_at(p, wrong), std::invalid_argument);
}

TEST(AcsOctree, QueriesOutsideTheBoxClampToIt) {
  OctreeControlSpace cs(unit_box(), params());
  cs.build(sphere_sources(300, 3, 0.01), BuildMethod::kIntersection);
  const Eigen::AlignedBox3d& b = cs.box();
  std::mt19937_64 rng(19);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p = testing::random_point(rng, Eigen::AlignedBox3d(
        Eigen::Vector3d::Constant(-3), Eigen::Vector3d::Constant(4)));
    const Eigen::Vector3d q = p.cwiseMax(b.min()).cwiseMin(b.max());
    EXPECT_EQ(cs.length_form_at(p), cs.length_form_at(q));
  }
  const Eigen::Vector3d nan(std::nan(""), 0.5, 0.5);
  EXPECT_TRUE(cs.length_form_at(nan).allFinite());
}

TEST(AcsOctree, LogEuclideanQueriesInterpolateBetweenNodeSizes) {
  OctreeControlSpace cs(unit_box(), params());
  cs.build(sphere_sources(300, 3, 0.01), BuildMethod::kIntersection);
  std::mt19937_64 rng(23);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p = testing::random_point(rng, cs.box());
    const Metric lin = cs.metric_at(p);
    const Metric log = cs.metric_at(p, InterpolationMode::kLogEuclidean);
    // Both blend the same nodes: sizes within the nodes' range, close to each other.
    EXPECT_GE(log.sizes()(0), 1e-4 * (1 - 1e-9));
    EXPECT_LE(log.sizes()(2), 0.2 * (1 + 1e-9));
    EXPECT_LE(nonconformity_length_form(lin, log), 1.0);
  }
}

TEST(AcsOctree, BadSourcesAreRejectedWithIndexAndReason) {
  OctreeControlSpace cs(unit_box(), params());
  std::vector<MetricSource> s = sphere_sources(10, 1, 0.01);
  auto expect_bad = [&](std::vector<MetricSource> bad, InputError::Kind kind, const char* what) {
    try {
      cs.build(bad, BuildMethod::kIntersection);
      ADD_FAILURE() << "accepted " << what;
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), kind) << what;
      EXPECT_EQ(e.location(), "source 7") << what;
      EXPECT_NE(std::string(e.what()).find("source 7"), std::string::npos);
    }
  };
  auto b1 = s;
  b1[7].position.x() = std::nan("");
  expect_bad(b1, InputError::Kind::kNonFinite, "NaN position");
  auto b2 = s;
  Eigen::Matrix3d t = Eigen::Matrix3d::Identity();
  t(1, 1) = std::numeric_limits<double>::infinity();
  b2[7].metric = Metric::from_length_form(t);
  expect_bad(b2, InputError::Kind::kNonFinite, "infinite tensor");
  auto b3 = s;
  b3[7].metric = Metric::from_length_form(Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix());
  expect_bad(b3, InputError::Kind::kInvalidParameter, "indefinite tensor");
  auto b4 = s;
  b4[7].position = Eigen::Vector3d(10, 0, 0);
  expect_bad(b4, InputError::Kind::kInvalidParameter, "far outside the box");
  // A rejected batch leaves a live space untouched.
  cs.build(s, BuildMethod::kIntersection);
  const Eigen::Matrix3d before = cs.length_form_at(s[0].position);
  EXPECT_THROW(cs.update(b4), InputError);
  EXPECT_EQ(cs.length_form_at(s[0].position), before);
}

TEST(AcsOctree, InvalidParametersAreRejectedWithTheirName) {
  auto bad = [](auto tweak, const char* field) {
    ControlSpaceParameters p = params();
    tweak(p);
    try {
      OctreeControlSpace cs(unit_box(), p);
      ADD_FAILURE() << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), InputError::Kind::kInvalidParameter);
      EXPECT_EQ(e.location(), field);
    }
  };
  bad([](ControlSpaceParameters& p) { p.h_min = 1.0; }, "h_min");
  bad([](ControlSpaceParameters& p) { p.h_max = -1.0; }, "h_max");
  bad([](ControlSpaceParameters& p) { p.beta = 1.0; }, "beta");
  bad([](ControlSpaceParameters& p) { p.split_delta = 0.0; }, "split_delta");
  bad([](ControlSpaceParameters& p) { p.split_length = std::nan(""); }, "split_length");
  bad([](ControlSpaceParameters& p) { p.max_depth = 16; }, "max_depth");
  EXPECT_THROW(OctreeControlSpace(Eigen::AlignedBox3d(), params()), InputError);
  const Eigen::AlignedBox3d point(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_THROW(OctreeControlSpace(point, params()), InputError);
}

}  // namespace
}  // namespace acsmesh

namespace acsmesh {
namespace {

TEST(AcsOctreeQueries, SortedBatchEqualsSingleQueriesInsideAndOutsideTheBox) {
  // The batched path visits points in Morton order with a leaf cache; results must land at
  // their own index and equal the single-point query exactly, also for clamped points.
  const ControlSpaceParameters p = testing::test_parameters();
  OctreeControlSpace cs(testing::unit_box(), p);
  cs.build(testing::sphere_sources(800, 61, 0.01), BuildMethod::kIntersection);
  std::mt19937_64 rng(62);
  const Eigen::AlignedBox3d wide(Eigen::Vector3d::Constant(-0.2), Eigen::Vector3d::Constant(1.2));
  std::vector<Eigen::Vector3d> pts(5000);
  for (auto& x : pts) x = testing::random_point(rng, wide);
  pts[7] = Eigen::Vector3d(std::nan(""), 0.5, 0.5);
  std::vector<Metric> out(pts.size());
  cs.metric_at(pts, out);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(out[i].length_form(), cs.metric_at(pts[i]).length_form()) << "point " << i;
  }
}

}  // namespace
}  // namespace acsmesh

namespace acsmesh {
namespace {

TEST(AcsOctreeQueries, ClusteredBatchWithSharedDescentsEqualsSingleQueries) {
  // Points packed near the refined sphere (many per leaf, neighbours differing in deep levels
  // only), plus points across root cells and outside the box: the batched path starts each
  // descent from the cell shared with the previous point, and must land in the same leaf.
  const ControlSpaceParameters p = testing::test_parameters();
  OctreeControlSpace cs(testing::unit_box(), p);
  cs.build(testing::sphere_sources(3000, 71, 0.003), BuildMethod::kIntersection);
  ASSERT_GE(cs.stats().max_depth, 5);
  std::mt19937_64 rng(72);
  std::normal_distribution<> jitter(0.0, 1e-3);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& s : testing::sphere_sources(20000, 73, 0.003)) {
    pts.push_back(s.position + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
  }
  const Eigen::AlignedBox3d wide(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(1.5));
  for (int i = 0; i < 3000; ++i) pts.push_back(testing::random_point(rng, wide));
  // Exactly on lattice planes and on the box faces.
  for (int i = 0; i <= 64; ++i) pts.push_back(cs.box().min() + cs.box().sizes() * (i / 64.0));
  std::shuffle(pts.begin(), pts.end(), rng);
  std::vector<Metric> out(pts.size());
  cs.metric_at(pts, out);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(out[i].length_form(), cs.metric_at(pts[i]).length_form()) << "point " << i;
  }
}

}  // namespace
}  // namespace acsmesh
