#include "acsmesh/metric_length.hpp"

#include "acsmesh/metric_interpolation.hpp"
#include "metric_test_support.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace acsmesh {
namespace {

using testing::MetricSampler;
using testing::rel_diff;

// Composite Simpson of |T(t)⁻¹e| over [0, 1] with n (even) intervals: the reference length.
double quadrature(const std::function<Metric(double)>& path, const Eigen::Vector3d& e, int n) {
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * metric_length(path(static_cast<double>(i) / n), e);
  }
  return sum / (3.0 * n);
}

// A pair of end metrics whose sizes differ by up to `variation` along the edge.
struct EdgeCase {
  Metric a, b;
  Eigen::Vector3d e;
};
EdgeCase varying_edge(MetricSampler& rs, double variation, bool coaxial) {
  const Eigen::Matrix3d ra = rs.rotation();
  const Eigen::Matrix3d rb = coaxial ? ra : rs.rotation();
  const Eigen::Vector3d ha = rs.sizes(4.0);
  // Coaxial ends differ by one factor, so T(t) stays a multiple of T_a along the edge.
  const Eigen::Vector3d hb =
      rs.log_uniform(1.0, variation) *
      (coaxial ? ha
               : ha.cwiseProduct(Eigen::Vector3d(rs.uniform(0.8, 1.25), rs.uniform(0.8, 1.25),
                                                 rs.uniform(0.8, 1.25))));
  EdgeCase c{Metric::from_sizes(ha, ra), Metric::from_sizes(hb, rb), rs.unit_vector()};
  if (rs.uniform(0, 1) < 0.5) std::swap(c.a, c.b);
  c.e *= ha(1) * rs.uniform(0.5, 2.0);
  return c;
}

TEST(MetricLength, IsTheLengthOfTheVectorMappedToMetricSpace) {
  MetricSampler rs(301);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d h = rs.sizes(1e4);
    const Eigen::Matrix3d r = rs.rotation();
    const Metric m = Metric::from_sizes(h, r);
    const Eigen::Vector3d v = rs.unit_vector() * rs.log_uniform(1e-3, 1e3);
    // In the principal frame the metric length is |diag(1/h)·Rᵀv|.
    const double expected = h.cwiseInverse().cwiseProduct(r.transpose() * v).norm();
    EXPECT_LE(rel_diff(metric_length(m, v), expected), testing::tol_for(h(2) / h(0)));
    // A principal direction gets exactly its size.
    EXPECT_LE(rel_diff(directional_size(m, r.col(i % 3)), h(i % 3)), testing::tol_for(h(2) / h(0)));
    EXPECT_LE(rel_diff(directional_size(m, 7.0 * r.col(i % 3)), h(i % 3)),
              testing::tol_for(h(2) / h(0)));
  }
  EXPECT_EQ(metric_length(Metric::isotropic(2.0), Eigen::Vector3d::Zero()), 0.0);
}

TEST(MetricLength, EdgeRulesAgreeForAConstantMetric) {
  MetricSampler rs(302);
  for (int i = 0; i < 1000; ++i) {
    const Metric m = rs.metric(1e3);
    const Eigen::Vector3d e = rs.unit_vector() * rs.log_uniform(1e-3, 1e3);
    const double l = metric_length(m, e);
    EXPECT_LE(rel_diff(edge_length_midpoint(m, m, e), l), 1e-13);
    EXPECT_LE(rel_diff(edge_length_linear(m, m, e), l), 1e-13);
    EXPECT_LE(rel_diff(edge_length_geometric(m, m, e), l), 1e-13);
  }
  EXPECT_EQ(edge_length_linear(Metric(), Metric(), Eigen::Vector3d::Zero()), 0.0);
  EXPECT_EQ(edge_length_geometric(Metric(), Metric(), Eigen::Vector3d::Zero()), 0.0);
}

TEST(MetricLength, ClosedFormsAreAccurateAcrossEqualEndLengths) {
  // The logarithmic mean L of 1 ± u lies between the geometric and arithmetic means and equals
  // (2G + A)/3 up to u⁴/180: this holds on both sides of the series/logarithm switch.
  for (double u : {0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.0099, 0.01, 0.0101, 0.1, 0.5}) {
    const double la = 1.0 + u, lb = 1.0 - u;
    const double g = std::sqrt(la * lb), a = 1.0;
    const double l = geometric_size_edge_length(la, lb);
    EXPECT_LE(l, a * (1 + 1e-15)) << u;
    EXPECT_GE(l, g * (1 - 1e-15)) << u;
    if (u <= 0.1) {
      EXPECT_NEAR(l, (2 * g + a) / 3, u * u * u * u / 150 + 1e-15) << u;
    }
    EXPECT_EQ(l, geometric_size_edge_length(lb, la)) << u;
    // The linear-size form is the reciprocal of the log mean of the reciprocals.
    const double lin = linear_size_edge_length(la, lb);
    EXPECT_NEAR(1.0 / lin, geometric_size_edge_length(1 / la, 1 / lb), 1e-15) << u;
    EXPECT_LE(lin, l * (1 + 1e-15)) << u;  // harmonic-side mean lies below the log mean
  }
}

TEST(MetricLength, LinearRuleIsExactForLinearlyInterpolatedProportionalMetrics) {
  MetricSampler rs(303);
  for (int i = 0; i < 200; ++i) {
    const EdgeCase c = varying_edge(rs, 30.0, true);
    const auto path = [&](double t) { return interpolate_linear(c.a, c.b, t); };
    const double ref = quadrature(path, c.e, 4000);
    if (i % 2 == 0) {
      // Isotropic ends: the size along e is exactly linear.
      const Metric ia = Metric::isotropic(c.a.sizes()(0));
      const Metric ib = Metric::isotropic(c.b.sizes()(2));
      const double ref_iso =
          quadrature([&](double t) { return interpolate_linear(ia, ib, t); }, c.e, 4000);
      EXPECT_LE(rel_diff(edge_length_linear(ia, ib, c.e), ref_iso), 1e-7) << "case " << i;
    }
    // T_b = c·T_a: the size along e is exactly linear, the rule exact, the midpoint not.
    EXPECT_LE(rel_diff(edge_length_linear(c.a, c.b, c.e), ref), 1e-7) << "case " << i;
    const double ratio = c.b.sizes()(0) / c.a.sizes()(0);
    if (ratio > 4.0 || ratio < 0.25) {
      EXPECT_GT(rel_diff(edge_length_midpoint(c.a, c.b, c.e), ref), 0.01) << "case " << i;
    }
  }
}

TEST(MetricLength, AccurateRulesBeatTheMidpointForStronglyVaryingMetrics) {
  // General case: end metrics with different orientations and sizes varying up to 30x along
  // the edge. Each accurate rule is compared with quadrature along its own interpolation.
  MetricSampler rs(304);
  double sum_lin = 0, sum_mid_lin = 0, sum_geo = 0, sum_mid_geo = 0;
  int lin_better = 0, geo_better = 0, strong = 0;
  constexpr int kEdges = 100;
  for (int i = 0; i < kEdges; ++i) {
    const EdgeCase c = varying_edge(rs, 30.0, false);
    const double ref_lin =
        quadrature([&](double t) { return interpolate_linear(c.a, c.b, t); }, c.e, 2000);
    const double ref_geo =
        quadrature([&](double t) { return interpolate_log_euclidean(c.a, c.b, t); }, c.e, 2000);
    const double e_lin = rel_diff(edge_length_linear(c.a, c.b, c.e), ref_lin);
    const double e_mid_lin = rel_diff(edge_length_midpoint(c.a, c.b, c.e), ref_lin);
    const double e_geo = rel_diff(edge_length_geometric(c.a, c.b, c.e), ref_geo);
    const double e_mid_geo =
        rel_diff(metric_length(interpolate_log_euclidean(c.a, c.b, 0.5), c.e), ref_geo);
    sum_lin += e_lin;
    sum_mid_lin += e_mid_lin;
    sum_geo += e_geo;
    sum_mid_geo += e_mid_geo;
    // Per edge, the accurate rules must win where the length changes by 3x or more along e.
    const double la = metric_length(c.a, c.e), lb = metric_length(c.b, c.e);
    if (std::max(la, lb) > 3.0 * std::min(la, lb)) {
      ++strong;
      lin_better += e_lin <= e_mid_lin;
      geo_better += e_geo <= e_mid_geo;
    }
  }
  std::printf(
      "mean rel. error: linear %.4f vs midpoint %.4f; geometric %.4f vs midpoint %.4f;"
      " better in %d and %d of %d strongly varying\n",
      sum_lin / kEdges, sum_mid_lin / kEdges, sum_geo / kEdges, sum_mid_geo / kEdges, lin_better,
      geo_better, strong);
  EXPECT_LT(sum_lin, 0.5 * sum_mid_lin);
  EXPECT_LT(sum_geo, 0.5 * sum_mid_geo);
  EXPECT_GE(strong, kEdges / 4);
  EXPECT_EQ(lin_better, strong);
  EXPECT_EQ(geo_better, strong);
}

}  // namespace
}  // namespace acsmesh
