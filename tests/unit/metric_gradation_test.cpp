#include "acsmesh/metric_gradation.hpp"

#include "acsmesh/metric_length.hpp"
#include "metric_test_support.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace acsmesh
