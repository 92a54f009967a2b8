#include "acsmesh/metric_intersection.hpp"

#include "acsmesh/metric_length.hpp"
#include "metric_test_support.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <limits>

namespace acsmesh {
namespace {

using testing::MetricSampler;
using testing::rel_diff;
using testing::spread;
using testing::tol_for;

constexpr int kCases = 2000;
constexpr int kDirections = 24;

TEST(MetricIntersection, AsksNoLargerSizeThanEitherInputInAnyDirection) {
  MetricSampler rs(101);
  for (int i = 0; i < kCases; ++i) {
    const Metric a = rs.any_metric();
    const Metric b = rs.any_metric();
    const Metric c = intersect(a, b);
    ASSERT_EQ(c.problem(), "") << "case " << i;
    const double tol = tol_for(spread(a, b));
    for (int k = 0; k < kDirections; ++k) {
      const Eigen::Vector3d u = rs.unit_vector();
      const double lc = metric_length(c, u);
      EXPECT_GE(lc, metric_length(a, u) * (1.0 - tol)) << "case " << i;
      EXPECT_GE(lc, metric_length(b, u) * (1.0 - tol)) << "case " << i;
    }
  }
}

TEST(MetricIntersection, IsCommutative) {
  MetricSampler rs(102);
  for (int i = 0; i < kCases; ++i) {
    const Metric a = rs.any_metric();
    const Metric b = rs.any_metric();
    const Metric ab = intersect(a, b);
    const Metric ba = intersect(b, a);
    const double tol = tol_for(spread(a, b));
    for (int k = 0; k < kDirections; ++k) {
      const Eigen::Vector3d u = rs.unit_vector();
      EXPECT_LE(rel_diff(metric_length(ab, u), metric_length(ba, u)), tol) << "case " << i;
    }
  }
}

TEST(MetricIntersection, IsIdempotent) {
  MetricSampler rs(103);
  for (int i = 0; i < kCases; ++i) {
    const Metric a = rs.any_metric();
    EXPECT_EQ(intersect(a, a), a);
    // Equal up to rounding (rebuilt from its own frame) must also come back as itself.
    const MetricFrame f = a.frame();
    const Metric a2 = Metric::from_sizes(f.sizes, f.directions);
    const Metric c = intersect(a, a2);
    const double tol = tol_for(spread(a));
    for (int k = 0; k < kDirections; ++k) {
      const Eigen::Vector3d u = rs.unit_vector();
      EXPECT_LE(rel_diff(metric_length(c, u), metric_length(a, u)), tol) << "case " << i;
    }
  }
}

TEST(MetricIntersection, TakesTheSmallerSizeAlongCommonPrincipalDirections) {
  MetricSampler rs(104);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Matrix3d r = rs.rotation();
    const Eigen::Vector3d ha = rs.sizes(1e8);
    Eigen::Vector3d hb = rs.sizes(1e8);
    // Shuffle so that the smaller size is sometimes in a and sometimes in b per axis.
    std::swap(hb(0), hb(i % 3));
    const Metric c = intersect(Metric::from_sizes(ha, r), Metric::from_sizes(hb, r));
    const double tol =
        tol_for(std::max(ha.maxCoeff(), hb.maxCoeff()) / std::min(ha.minCoeff(), hb.minCoeff()));
    for (int d = 0; d < 3; ++d) {
      const double expected = std::min(ha(d), hb(d));
      EXPECT_LE(rel_diff(directional_size(c, r.col(d)), expected), tol)
          << "case " << i << " axis " << d;
    }
  }
}

TEST(MetricIntersection, IsTheLargestContainedMetric) {
  // Along the generalized eigenvectors v of (M1, M2) — the simultaneous-reduction basis — the
  // intersection's length equals the larger of the two inputs: it is not smaller than needed.
  // Reference computed independently on M with a generalized eigen solver (moderate spread,
  // where that naive route is accurate).
  MetricSampler rs(105);
  for (int i = 0; i < kCases; ++i) {
    const Metric a = rs.metric(1e3);
    const Metric b = rs.metric(1e3);
    const Metric c = intersect(a, b);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> ges(b.tensor(), a.tensor());
    ASSERT_EQ(ges.info(), Eigen::Success);
    for (int d = 0; d < 3; ++d) {
      const Eigen::Vector3d v = ges.eigenvectors().col(d);
      const double expected = std::max(metric_length(a, v), metric_length(b, v));
      EXPECT_LE(rel_diff(metric_length(c, v), expected), 1e-7) << "case " << i;
    }
  }
}

TEST(MetricIntersection, OfIsotropicMetricsIsTheSmallerSize) {
  MetricSampler rs(106);
  for (int i = 0; i < kCases; ++i) {
    const double h1 = rs.log_uniform(1e-4, 1e4);
    const double h2 = rs.log_uniform(1e-4, 1e4);
    const Metric c = intersect(Metric::isotropic(h1), Metric::isotropic(h2));
    const Eigen::Vector3d h = c.sizes();
    for (int d = 0; d < 3; ++d) EXPECT_LE(rel_diff(h(d), std::min(h1, h2)), 1e-13);
  }
}

TEST(MetricIntersection, StaysFiniteAndPositiveDefiniteForExtremeRatios) {
  MetricSampler rs(107);
  for (int i = 0; i < kCases; ++i) {
    const Metric a = Metric::from_sizes(1e-4, 1e-4 * rs.log_uniform(1, 1e8), 1e4, rs.rotation());
    const Metric b = i % 2 ? Metric::isotropic(i % 4 == 1 ? 1e-4 : 1e4)
                           : Metric::from_sizes(1e-4, 1e4, 1e4, rs.rotation());
    const Metric c = intersect(a, b);
    ASSERT_EQ(c.problem(), "") << "case " << i;
    const Eigen::Vector3d h = c.sizes();
    // No size above the inputs' largest; max(λ, μ) <= λ + μ in the reduced basis gives
    // M1 ∩ M2 <= M1 + M2, hence no size below the smallest input size over √2.
    EXPECT_LE(h(2), 1e4 * (1 + 1e-6));
    EXPECT_GE(h(0), 1e-4 / std::sqrt(2.0) * (1 - 1e-6));
    for (int k = 0; k < kDirections; ++k) {
      const Eigen::Vector3d u = rs.unit_vector();
      const double la = metric_length(a, u), lb = metric_length(b, u), lc = metric_length(c, u);
      EXPECT_LE(lc * lc, (la * la + lb * lb) * (1 + 1e-6)) << "case " << i;
      EXPECT_GE(lc, std::max(la, lb) * (1 - 1e-6)) << "case " << i;
    }
  }
}

// The pivot test behind metric_contains and the gradation's inside test: it must answer as the
// SVD for matrices on both sides of the bound, 1e-9 relative away from it (square, graded and
// rotated ones, singular values 1e-4..1e4 around it), and say false for non-finite entries.
TEST(MetricIntersection, TheSingularValueBoundAnswersAsTheSvd) {
  MetricSampler rs(311);
  int below = 0, above = 0;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Vector3d sigma(rs.log_uniform(1e-4, 1.0), rs.log_uniform(1e-4, 1.0), 1.0);
    // The largest one just below or just above 1, or anywhere.
    const int kind = i % 3;
    sigma(2) = kind == 0
                   ? 1.0 - rs.log_uniform(1e-9, 1e-2)
                   : (kind == 1 ? 1.0 + rs.log_uniform(1e-9, 1e-2) : rs.log_uniform(1e-4, 1e4));
    const Eigen::Matrix3d x = rs.rotation() * sigma.asDiagonal() * rs.rotation().transpose();
    const double bound = rs.log_uniform(0.25, 4.0);
    const Eigen::Matrix3d scaled = std::sqrt(bound) * x;
    const double largest = Eigen::JacobiSVD<Eigen::Matrix3d>(scaled).singularValues()(0);
    const double ratio = largest * largest / bound;
    if (std::abs(ratio - 1.0) < 1e-9) continue;
    const bool expected = ratio < 1.0;
    (expected ? below : above)++;
    ASSERT_EQ(largest_singular_value_squared_below(scaled, bound), expected) << "case " << i;
  }
  EXPECT_GT(below, 5000);
  EXPECT_GT(above, 5000);
  Eigen::Matrix3d bad = 0.5 * Eigen::Matrix3d::Identity();
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(largest_singular_value_squared_below(bad, 1.0));
  bad(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(largest_singular_value_squared_below(bad, 1.0));
}

}  // namespace
}  // namespace acsmesh
