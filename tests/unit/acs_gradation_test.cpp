// Gradation smoothing and incremental updates of the octree control space.

#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/control_space_io.hpp"
#include "acsmesh/uniform_grid_control_space.hpp"

#include "acs_test_support.hpp"
#include "acsmesh/metric_gradation.hpp"
#include "acsmesh/metric_length.hpp"
#include "acsmesh/metric_nonconformity.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

namespace acsmesh {
namespace {

using testing::sphere_sources;
using testing::unit_box;

std::vector<MetricSource> mixed_sources(int count, unsigned seed) {
  // Sphere sources plus a few strongly anisotropic, randomly rotated point sources.
  std::vector<MetricSource> s = sphere_sources(count, seed, 0.01);
  std::mt19937_64 rng(seed + 1);
  for (int i = 0; i < count / 10; ++i) {
    const Eigen::Matrix3d r =
        Eigen::Quaterniond::UnitRandom().toRotationMatrix();  // uses std::rand: seed it
    s.push_back({testing::random_point(rng, unit_box()), Metric::from_sizes(0.003, 0.01, 0.03, r)});
  }
  return s;
}

double worst_edge_gradation(const OctreeControlSpace& cs) {
  std::vector<Eigen::Vector3d> x;
  std::vector<Metric> m;
  cs.for_each_node([&](std::int64_t, const Eigen::Vector3d& p, const Metric& mm) {
    x.push_back(p);
    m.push_back(mm);
  });
  double worst = 1.0;
  for (const auto& e : cs.node_edges()) {
    worst = std::max(worst, gradation(x[e.a], m[e.a], x[e.b], m[e.b]));
  }
  return worst;
}

// Worst gradation over 1000 random segments, half short ones (through the refined shell), half
// long: both the local measure (consecutive samples, 200 steps) and the global one (the
// segment's end points against its metric length L: max_u |ln h_u(q)/h_u(p)| / L), as
// exp(...) so that both compare with β (docs/control-space.md, "gradation measure").
struct SegmentWorst {
  double local = 1.0;
  double global = 1.0;
};

SegmentWorst worst_segment_gradation(const ControlSpace& cs, unsigned seed) {
  std::mt19937_64 rng(seed);
  SegmentWorst w;
  constexpr int kSteps = 200;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d a = testing::random_point(rng, cs.box());
    Eigen::Vector3d b = testing::random_point(rng, cs.box());
    if (i % 2) b = a + 0.05 * (b - a);
    w.local = std::max(w.local, testing::segment_gradation(cs, a, b, kSteps));
    double length = 0.0;
    Metric mp = cs.metric_at(a);
    for (int k = 1; k <= kSteps; ++k) {
      const Metric m = cs.metric_at(a + (b - a) * (double(k) / kSteps));
      length += edge_length_linear(mp, m, (b - a) / kSteps);
      mp = m;
    }
    // log_gradation divides by the two-point length; rescale to the sampled length L.
    const double lg = log_gradation(a, cs.metric_at(a), b, mp) *
                      edge_length_linear(cs.metric_at(a), mp, b - a) / length;
    w.global = std::max(w.global, std::exp(lg));
  }
  return w;
}

TEST(AcsGradation, BoundedAlongEveryOctreeEdgeForAnisotropicFields) {
  std::srand(3);
  for (BuildMethod method : {BuildMethod::kIntersection, BuildMethod::kAverage}) {
    OctreeControlSpace cs(unit_box(), testing::test_parameters());
    cs.build(mixed_sources(400, 21), method);
    EXPECT_LE(worst_edge_gradation(cs), cs.parameters().beta * 1.01);
  }
}

TEST(AcsGradation, BoundedAlongRandomSegmentsForIsotropicFields) {
  // Isotropic sizes varying over the sphere plus finer point sources (hanging nodes galore).
  std::vector<MetricSource> s = sphere_sources(400, 21, 0.01);
  for (auto& x : s) x.metric = Metric::isotropic(x.metric.sizes()(0));
  std::mt19937_64 rng(22);
  for (int i = 0; i < 40; ++i)
    s.push_back({testing::random_point(rng, unit_box()), Metric::isotropic(0.003)});
  for (BuildMethod method : {BuildMethod::kIntersection, BuildMethod::kAverage}) {
    OctreeControlSpace cs(unit_box(), testing::test_parameters());
    cs.build(s, method);
    EXPECT_LE(worst_edge_gradation(cs), cs.parameters().beta * 1.01);
    const SegmentWorst worst = worst_segment_gradation(cs, 29);
    EXPECT_LE(worst.local, cs.parameters().beta * 1.01) << "method " << int(method);
    EXPECT_LE(worst.global, cs.parameters().beta * 1.01) << "method " << int(method);
    RecordProperty("worst_segment_isotropic_" + std::to_string(int(method)),
                   std::to_string(worst.local));
  }
}

// Anisotropic source sets: the sphere field (anisotropy 2, frames rotating with the normal) and
// the mixed set (plus randomly rotated 0.003 x 0.01 x 0.03 point sources, anisotropy 10).
std::vector<std::vector<MetricSource>> anisotropic_sets() {
  std::srand(3);
  return {sphere_sources(400, 21, 0.01), mixed_sources(400, 21)};
}

TEST(AcsGradation, OctreeBoundedAlongRandomSegmentsForAnisotropicFields) {
  // Before the κ rule (edge_log_ratio_from) the sphere field reached 2.45 = 1.23·β here.
  int set = 0;
  for (const auto& s : anisotropic_sets()) {
    for (BuildMethod method : {BuildMethod::kIntersection, BuildMethod::kAverage}) {
      OctreeControlSpace cs(unit_box(), testing::test_parameters());
      cs.build(s, method);
      const SegmentWorst worst = worst_segment_gradation(cs, 31 + set);
      EXPECT_LE(worst.local, cs.parameters().beta * 1.01)
          << "set " << set << " method " << int(method);
      EXPECT_LE(worst.global, cs.parameters().beta * 1.01) << "set " << set;
      std::cout << "octree set " << set << " method " << int(method) << ": local " << worst.local
                << " global " << worst.global << "\n";
    }
    ++set;
  }
}

TEST(AcsGradation, UniformGridBoundedAlongRandomSegmentsForAnisotropicFields) {
  int set = 0;
  for (const auto& s : anisotropic_sets()) {
    for (BuildMethod method : {BuildMethod::kIntersection, BuildMethod::kAverage}) {
      UniformGridControlSpace cs(unit_box(), testing::test_parameters(), 41);
      cs.build(s, method);
      const SegmentWorst worst = worst_segment_gradation(cs, 37 + set);
      EXPECT_LE(worst.local, cs.parameters().beta * 1.01)
          << "set " << set << " method " << int(method);
      EXPECT_LE(worst.global, cs.parameters().beta * 1.01) << "set " << set;
      std::cout << "grid set " << set << " method " << int(method) << ": local " << worst.local
                << " global " << worst.global << "\n";
    }
    ++set;
  }
}

TEST(AcsGradation, EdgeModeBoundsEdgesOnlyAndDiagonalsExceedBeta) {
  // The authors' rule (β on axis edges) is weaker along diagonals: why kSegments is default.
  ControlSpaceParameters p = testing::test_parameters();
  p.gradation = GradationMode::kEdges;
  OctreeControlSpace cs(unit_box(), p);
  const MetricSource s{Eigen::Vector3d(0.5, 0.5, 0.5), Metric::isotropic(0.002)};
  cs.build(std::span(&s, 1), BuildMethod::kIntersection);
  std::vector<Eigen::Vector3d> x;
  std::vector<Metric> m;
  cs.for_each_node([&](std::int64_t, const Eigen::Vector3d& q, const Metric& mm) {
    x.push_back(q);
    m.push_back(mm);
  });
  double worst_edge = 1.0;
  for (const auto& e : cs.node_edges()) {
    worst_edge = std::max(worst_edge, gradation(x[e.a], m[e.a], x[e.b], m[e.b]));
  }
  EXPECT_LE(worst_edge, 2.0 * 1.01);
  const double diag = testing::segment_gradation(cs, Eigen::Vector3d(0.5, 0.5, 0.5),
                                                 Eigen::Vector3d(0.6, 0.6, 0.6), 400);
  EXPECT_GT(diag, 2.0 * 1.1);
}

// Reference: sweep every edge in both directions until nothing changes; returns the worst δ_T
// between that fixpoint and the heap-ordered smoothing of the same raw field.
double heap_vs_sweeps(const std::vector<MetricSource>& sources) {
  OctreeControlSpace cs(unit_box(), testing::test_parameters());
  cs.update(sources, /*smooth=*/false);
  // Reference: sweep every edge in both directions until nothing changes.
  std::vector<Eigen::Vector3d> x;
  std::vector<Metric> m;
  cs.for_each_node([&](std::int64_t, const Eigen::Vector3d& q, const Metric& mm) {
    x.push_back(q);
    m.push_back(mm);
  });
  const auto edges = cs.node_edges();
  int sweeps = 0;
  for (bool changed = true; changed && sweeps < 10000; ++sweeps) {
    changed = false;
    for (const auto& e : edges) {
      for (int dir = 0; dir < 2; ++dir) {
        const auto a = dir ? e.b : e.a, b = dir ? e.a : e.b;
        const double ratio = std::exp(edge_log_ratio_from(
            cs.parameters(), e.beta, m[a].length_form(), m[a].inverse_length_form()));
        const Metric nb = bound_by_gradation(x[a], m[a], x[b], m[b], ratio);
        if ((nb.length_form() - m[b].length_form()).norm() > 1e-12 * m[b].length_form().norm()) {
          m[b] = nb;
          changed = true;
        }
      }
    }
  }
  EXPECT_LT(sweeps, 10000);
  EXPECT_GT(sweeps, 2);  // a real propagation, not a trivial case
  cs.smooth();
  double worst = 0.0;
  cs.for_each_node([&](std::int64_t i, const Eigen::Vector3d&, const Metric& mm) {
    worst = std::max(worst, nonconformity_length_form(mm, m[i]));
  });
  std::cout << "sweeps " << sweeps << " worst " << worst << "\n";
  return worst;
}

TEST(AcsGradation, HeapOrderMatchesRepeatedSweeps) {
  // Isotropic: the fixpoint is unique (Dijkstra), so both agree to rounding.
  std::vector<MetricSource> iso = sphere_sources(60, 31, 0.01);
  for (auto& x : iso) x.metric = Metric::isotropic(x.metric.sizes()(0));
  EXPECT_LE(heap_vs_sweeps(iso), 1e-6);
  // Anisotropic: intersections in a different order reach a slightly different fixpoint.
  EXPECT_LE(heap_vs_sweeps(sphere_sources(60, 31, 0.01)), 0.1);
}

TEST(AcsGradation, IncrementalUpdateMatchesRebuildAndStaysLocal) {
  std::srand(7);
  const auto base = sphere_sources(2000, 41, 0.01);
  std::vector<MetricSource> extra;
  std::mt19937_64 rng(43);
  for (int i = 0; i < 100; ++i) {
    // A patch of finer requests on one side of the sphere.
    Eigen::Vector3d n = Eigen::Vector3d(1, 0.2, 0.1) + 0.3 * testing::random_point(rng, unit_box());
    n.normalize();
    extra.push_back({Eigen::Vector3d::Constant(0.5) + 0.35 * n, Metric::isotropic(0.004)});
  }
  OctreeControlSpace live(unit_box(), testing::test_parameters());
  live.build(base, BuildMethod::kIntersection);
  const std::size_t nodes = live.stats().nodes;
  const ControlSpaceUpdateReport rep = live.update(extra);
  std::vector<MetricSource> all = base;
  all.insert(all.end(), extra.begin(), extra.end());
  OctreeControlSpace full(unit_box(), testing::test_parameters());
  full.build(all, BuildMethod::kIntersection);
  // Same field at every source and at points near the sphere, within δ_T <= 0.25.
  double worst = 0.0;
  for (const auto& s : all) {
    worst = std::max(
        worst, nonconformity_length_form(live.metric_at(s.position), full.metric_at(s.position)));
  }
  EXPECT_LE(worst, 0.25);
  RecordProperty("worst_delta_incremental_vs_rebuild", std::to_string(worst));
  // Both satisfy the new requests.
  for (const auto& s : extra) EXPECT_LE(live.metric_at(s.position).sizes()(2), 0.004 * (1 + 1e-9));
  const ControlSpaceUpdateReport rebuild = full.build(all, BuildMethod::kIntersection);
  std::cout << "incremental touched " << rep.nodes_touched << " of " << live.stats().nodes
            << " nodes (before " << nodes << "), rebuild touched " << rebuild.nodes_touched
            << ", worst delta " << worst << "\n";
  EXPECT_LT(rep.nodes_touched * 4, rebuild.nodes_touched);
  EXPECT_GT(rep.nodes_touched, 0u);
}

TEST(AcsGradation, RepeatedUpdatesMatchUpdatesOfAFreshCopy) {
  // Smoothing keeps per-node state between runs and resets only what it used; a space that
  // has been built and updated must then behave exactly like a freshly loaded copy of itself.
  for (GradationMode mode : {GradationMode::kSegments, GradationMode::kEdges}) {
    ControlSpaceParameters p = testing::test_parameters();
    p.gradation = mode;
    OctreeControlSpace live(unit_box(), p);
    live.build(sphere_sources(2000, 81, 0.01), BuildMethod::kIntersection);
    for (int round = 0; round < 3; ++round) {
      std::vector<MetricSource> extra = sphere_sources(60, 90 + round, 0.004);
      for (auto& s : extra) s.position += Eigen::Vector3d(0.02 * round, 0.0, 0.0);
      OctreeControlSpace fresh = deserialize_control_space(serialize_control_space(live));
      const ControlSpaceUpdateReport a = live.update(extra);
      const ControlSpaceUpdateReport b = fresh.update(extra);
      EXPECT_EQ(a.nodes_touched, b.nodes_touched);
      EXPECT_EQ(a.nodes_changed, b.nodes_changed);
      EXPECT_GT(a.nodes_touched, 0u);
      ASSERT_EQ(serialize_control_space(live), serialize_control_space(fresh)) << "round " << round;
    }
  }
}

}  // namespace
}  // namespace acsmesh
