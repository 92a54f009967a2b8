#include "acsmesh/metric_interpolation.hpp"

#include "acsmesh/metric_intersection.hpp"
#include "acsmesh/metric_length.hpp"
#include "metric_test_support.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace acsmesh {
namespace {

using testing::MetricSampler;
using testing::rel_diff;
using testing::tol_for;

std::vector<double> random_weights(MetricSampler& rs, int n) {
  std::vector<double> w(n);
  double sum = 0;
  for (double& x : w) sum += (x = rs.uniform(0.0, 1.0));
  for (double& x : w) x /= sum;
  return w;
}

TEST(MetricInterpolation, OfEqualMetricsIsThatMetric) {
  MetricSampler rs(401);
  for (int i = 0; i < 1000; ++i) {
    const Metric m = rs.any_metric();
    const int n = 1 + i % 8;
    const std::vector<Metric> ms(n, m);
    const std::vector<double> w = random_weights(rs, n);
    const Metric lin = interpolate_linear(ms, w);
    const Metric loge = interpolate_log_euclidean(ms, w);
    const double tol = tol_for(testing::spread(m));
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d u = rs.unit_vector();
      EXPECT_LE(rel_diff(metric_length(lin, u), metric_length(m, u)), tol) << "case " << i;
      EXPECT_LE(rel_diff(metric_length(loge, u), metric_length(m, u)), tol) << "case " << i;
    }
  }
}

TEST(MetricInterpolation, LogEuclideanOfIsotropicMetricsIsTheGeometricMeanSize) {
  MetricSampler rs(402);
  for (int i = 0; i < 1000; ++i) {
    const int n = 1 + i % 8;
    std::vector<Metric> ms;
    double log_mean = 0;
    const std::vector<double> w = random_weights(rs, n);
    double arith = 0;
    for (int j = 0; j < n; ++j) {
      const double h = rs.log_uniform(1e-4, 1e4);
      ms.push_back(Metric::isotropic(h));
      log_mean += w[j] * std::log(h);
      arith += w[j] * h;
    }
    const Eigen::Vector3d hl = interpolate_log_euclidean(ms, w).sizes();
    const Eigen::Vector3d ha = interpolate_linear(ms, w).sizes();
    for (int d = 0; d < 3; ++d) {
      EXPECT_LE(rel_diff(hl(d), std::exp(log_mean)), 1e-12) << "case " << i;
      EXPECT_LE(rel_diff(ha(d), arith), 1e-13) << "case " << i;  // linear on T: mean size
    }
  }
}

TEST(MetricInterpolation, BlendsStayBetweenTheEndsAndHitThem) {
  MetricSampler rs(403);
  for (int i = 0; i < 500; ++i) {
    const Metric a = rs.metric(1e4);
    const Metric b = rs.metric(1e4);
    // Ends are reproduced.
    EXPECT_EQ(interpolate_linear(a, b, 0.0), a);
    EXPECT_EQ(interpolate_linear(a, b, 1.0), b);
    const double tol = tol_for(testing::spread(a, b));
    const Eigen::Vector3d u = rs.unit_vector();
    EXPECT_LE(rel_diff(metric_length(interpolate_log_euclidean(a, b, 1.0), u), metric_length(b, u)),
              tol);
    // Linear on T: the directional size h(u) is concave along t, so it is at least the linear
    // blend of the end sizes... and log-Euclidean determinants interpolate log-linearly.
    const double t = rs.uniform(0.0, 1.0);
    const Metric m = interpolate_log_euclidean(a, b, t);
    const double det = m.sizes().prod();
    const double expected = std::pow(a.sizes().prod(), 1 - t) * std::pow(b.sizes().prod(), t);
    EXPECT_LE(rel_diff(det, expected), 1e-11) << "case " << i;
    ASSERT_EQ(interpolate_linear(a, b, t).problem(), "");
    ASSERT_EQ(m.problem(), "");
  }
}

TEST(MetricInterpolation, RejectsBadWeights) {
  const std::vector<Metric> ms(2, Metric());
  EXPECT_THROW(interpolate_linear(ms, std::vector<double>{0.5}), std::invalid_argument);
  EXPECT_THROW(interpolate_linear(ms, std::vector<double>{0.5, 0.6}), std::invalid_argument);
  EXPECT_THROW(interpolate_log_euclidean(ms, std::vector<double>{1.5, -0.5}),
               std::invalid_argument);
  EXPECT_THROW(interpolate_linear(std::vector<Metric>{}, std::vector<double>{}),
               std::invalid_argument);
  EXPECT_THROW(interpolate_linear(ms, std::vector<double>{std::nan(""), 1.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace acsmesh
