#include "acsmesh/metric_gradation.hpp"

#include "acsmesh/metric_length.hpp"
#include "metric_test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <stdexcept>

namespace acsmesh {
namespace {

using testing::MetricSampler;
using testing::rel_diff;

TEST(MetricGradation, IsExpOfTheSizeSlopeForIsotropicMetrics) {
  MetricSampler rs(701);
  for (int i = 0; i < 1000; ++i) {
    const double ha = rs.log_uniform(1e-3, 1e3), hb = rs.log_uniform(1e-3, 1e3);
    const Eigen::Vector3d xa = rs.unit_vector();
    const Eigen::Vector3d xb = xa + rs.unit_vector() * rs.log_uniform(1e-3, 1e3);
    const double slope = std::abs(hb - ha) / (xb - xa).norm();
    const double lg = log_gradation(xa, Metric::isotropic(ha), xb, Metric::isotropic(hb));
    EXPECT_LE(rel_diff(lg, slope), 1e-9) << "case " << i;
    const double lg_ba = log_gradation(xb, Metric::isotropic(hb), xa, Metric::isotropic(ha));
    EXPECT_LE(rel_diff(lg, lg_ba), 1e-12) << "case " << i;
    if (slope < 50) {
      EXPECT_LE(rel_diff(gradation(xa, Metric::isotropic(ha), xb, Metric::isotropic(hb)),
                         std::exp(slope)),
                1e-7);
    }
  }
}

TEST(MetricGradation, IsOneForEqualMetricsAndScaleFree) {
  MetricSampler rs(702);
  for (int i = 0; i < 500; ++i) {
    const Metric a = rs.metric(100.0), b = rs.metric(100.0);
    const Eigen::Vector3d xa = rs.unit_vector(), xb = rs.unit_vector();
    EXPECT_EQ(gradation(xa, a, xb, a), 1.0);
    const double lg = log_gradation(xa, a, xb, b);
    EXPECT_GT(lg, 0.0);
    // Scaling positions and sizes by the same factor leaves it unchanged.
    const double c = rs.log_uniform(1e-3, 1e3);
    const Metric ac = Metric::from_length_form(c * a.length_form());
    const Metric bc = Metric::from_length_form(c * b.length_form());
    EXPECT_LE(rel_diff(log_gradation(c * xa, ac, c * xb, bc), lg), 1e-9);
  }
  EXPECT_EQ(gradation(Eigen::Vector3d::Zero(), Metric::isotropic(1.0), Eigen::Vector3d::Zero(),
                      Metric::isotropic(2.0)),
            std::numeric_limits<double>::infinity());
}

TEST(MetricGradation, BoundIsExactForIsotropicMetrics) {
  MetricSampler rs(703);
  for (int i = 0; i < 1000; ++i) {
    const double ha = rs.log_uniform(1e-3, 1e3), hb = rs.log_uniform(1e-3, 1e3);
    const double beta = rs.uniform(1.05, 4.0);
    const Eigen::Vector3d xa = rs.unit_vector();
    const Eigen::Vector3d xb = xa + rs.unit_vector() * rs.log_uniform(1e-3, 1e3);
    const double dist = (xb - xa).norm();
    const Metric b2 =
        bound_by_gradation(xa, Metric::isotropic(ha), xb, Metric::isotropic(hb), beta);
    const double expected = std::min(hb, ha + std::log(beta) * dist);
    EXPECT_LE(rel_diff(b2.sizes()(0), expected), 1e-12) << "case " << i;
    EXPECT_LE(rel_diff(b2.sizes()(2), expected), 1e-12) << "case " << i;
    // After bounding, b grows from a no faster than beta.
    if (expected >= ha) {
      EXPECT_LE(gradation(xa, Metric::isotropic(ha), xb, b2), beta * (1 + 1e-9)) << "case " << i;
    }
  }
}

TEST(MetricGradation, BoundOnlyRefinesAndRespectsTheGrownNeighbour) {
  MetricSampler rs(704);
  for (int i = 0; i < 1000; ++i) {
    const Metric a = rs.metric(1e3), b = rs.metric(1e3);
    const Eigen::Vector3d xa = rs.unit_vector();
    const Eigen::Vector3d xb = xa + rs.unit_vector() * rs.log_uniform(1e-3, 10.0);
    const double beta = 2.0;
    const Metric b2 = bound_by_gradation(xa, a, xb, b, beta);
    const double eta = 1.0 + metric_length(a, xb - xa) * std::log(beta);
    const double tol = testing::tol_for(1e6);
    for (int k = 0; k < 16; ++k) {
      const Eigen::Vector3d u = rs.unit_vector();
      EXPECT_LE(directional_size(b2, u), directional_size(b, u) * (1 + tol)) << "case " << i;
      EXPECT_LE(directional_size(b2, u), eta * directional_size(a, u) * (1 + tol)) << "case " << i;
    }
    // Bounding twice changes nothing more.
    const Metric b3 = bound_by_gradation(xa, a, xb, b2, beta);
    const Eigen::Vector3d u = rs.unit_vector();
    EXPECT_LE(rel_diff(directional_size(b3, u), directional_size(b2, u)), tol) << "case " << i;
  }
  EXPECT_THROW(grown_metric(Metric(), Eigen::Vector3d::UnitX(), 1.0), std::invalid_argument);
}

double mat_diff(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).norm() / std::max(a.norm(), b.norm());
}

TEST(MetricGradation, FastLengthFormBoundAgreesWithTheReferenceBound) {
  // Unrelated metrics (anisotropy up to 1e3, some 1e6: mostly the SVD fallback) and
  // neighbour-like pairs (b a perturbed copy of a: the closed-form path); both must match
  // bound_by_gradation and report "no change" only when b is already inside.
  MetricSampler rs(705);
  int changed = 0, unchanged = 0;
  for (int i = 0; i < 4000; ++i) {
    const double aniso = i % 4 == 3 ? 1e6 : 1e3;
    const Metric a = rs.metric(aniso);
    const Metric b = i % 2 ? rs.metric(aniso)
                           : Metric::from_length_form(
                                 a.length_form() * rs.uniform(0.8, 1.5) +
                                 0.3 * rs.uniform(0.0, 1.0) * a.sizes()(0) *
                                     Metric::from_sizes(1, 2, 3, rs.rotation()).length_form());
    const Eigen::Vector3d e = rs.unit_vector() * rs.log_uniform(1e-3, 10.0);
    const double lb = std::log(rs.uniform(1.1, 3.0));
    Eigen::Matrix3d out;
    double lo = 0.0, hi = 0.0;
    const Eigen::Matrix3d ta = a.length_form();
    const bool did =
        bound_length_form_by_gradation(ta, ta.inverse(), b.length_form(), e, lb, out, lo, hi);
    const Metric ref = bound_by_gradation(Eigen::Vector3d::Zero(), a, e, b, std::exp(lb));
    if (!did) {
      ++unchanged;
      EXPECT_LE(mat_diff(ref.length_form(), b.length_form()), 1e-8) << "case " << i;
      continue;
    }
    ++changed;
    EXPECT_LE(mat_diff(out, ref.length_form()), 1e-6) << "case " << i;
    const Eigen::Vector3d h = Metric::from_length_form(out).sizes();
    EXPECT_LE(rel_diff(lo, h(0)), 1e-7) << "case " << i;
    EXPECT_LE(rel_diff(hi, h(2)), 1e-7) << "case " << i;
  }
  EXPECT_GT(changed, 500);
  EXPECT_GT(unchanged, 500);
}

TEST(MetricGradation, AxisFactorIsRootThreeForIsotropicAndBoundsEveryDirection) {
  MetricSampler rs(706);
  EXPECT_NEAR(
      axis_gradation_factor(Eigen::Matrix3d::Identity() * 3.0, Eigen::Matrix3d::Identity() / 3.0),
      std::sqrt(3.0), 1e-12);
  for (int i = 0; i < 500; ++i) {
    const Metric m = rs.metric(i % 2 ? 100.0 : 3.0);
    const Eigen::Matrix3d t = m.length_form(), ti = t.inverse();
    const double kappa = axis_gradation_factor(t, ti);
    const Eigen::Vector3d h = m.sizes();
    EXPECT_LE(kappa, std::sqrt(3.0) * h(2) / h(0) * (1 + 1e-9));
    double sampled = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d u = rs.unit_vector();
      double num = 0.0;
      for (int j = 0; j < 3; ++j) num += std::abs(u(j)) * ti.col(j).norm();
      sampled = std::max(sampled, num / (ti * u).norm());
    }
    // The closed form is the supremum: never below a sample, and (where the peak is not too
    // narrow for random directions to find it) samples come close.
    EXPECT_GE(kappa * (1 + 1e-9), sampled);
    if (h(2) < 4.0 * h(0)) {
      EXPECT_LE(kappa, sampled * 1.05) << "case " << i;
    }
  }
}

}  // namespace
}  // namespace acsmesh
