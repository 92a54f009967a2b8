#include "acsmesh/metric_nonconformity.hpp"

#include "metric_test_support.hpp"

#include <gtest/gtest.h>

namespace acsmesh {
namespace {

using testing::MetricSampler;
using testing::rel_diff;

TEST(MetricNonconformity, IsZeroForEqualMetrics) {
  MetricSampler rs(601);
  for (int i = 0; i < 1000; ++i) {
    const Metric m = rs.any_metric();
    EXPECT_EQ(nonconformity_tensor(m, m), 0.0);
    EXPECT_EQ(nonconformity_length_form(m, m), 0.0);
    // Equal up to rounding: δ is as small as the conditioning allows (κ on T, κ² on M).
    const Metric mm = rs.metric(100.0);
    const MetricFrame f = mm.frame();
    const Metric again = Metric::from_sizes(f.sizes, f.directions);
    const double k = testing::spread(mm);
    EXPECT_LE(nonconformity_length_form(mm, again), testing::tol_for(k)) << "case " << i;
    EXPECT_LE(nonconformity_tensor(mm, again), testing::tol_for(k * k)) << "case " << i;
  }
}

TEST(MetricNonconformity, IsSymmetricAndPositiveForDifferentMetrics) {
  MetricSampler rs(602);
  for (int i = 0; i < 1000; ++i) {
    const Metric a = rs.metric(100.0);
    const Metric b = rs.metric(100.0);
    const double dt = nonconformity_length_form(a, b), dm = nonconformity_tensor(a, b);
    EXPECT_GT(dt, 0.0);
    EXPECT_GT(dm, 0.0);
    EXPECT_LE(rel_diff(dt, nonconformity_length_form(b, a)), 1e-12);
    EXPECT_LE(rel_diff(dm, nonconformity_tensor(b, a)), 1e-12);
  }
}

TEST(MetricNonconformity, MatchesTheClosedFormForScaledMetrics) {
  // M2 = M1 scaled by s (T2 = T1/s): R1 + R2 = (s² + 1/s² − 2)·I on M, (1/s + s − 2)·I on T,
  // whose Frobenius norms are √3 times that; δ grows monotonically with the size ratio.
  MetricSampler rs(603);
  double last_t = 0;
  for (double s : {1.01, 1.1, 1.5, 2.0, 4.0, 10.0}) {
    const Metric a = rs.metric(1e3);
    const Metric b = Metric::from_length_form(a.length_form() / s);
    const double expected_m = std::sqrt(3.0) * (s * s + 1 / (s * s) - 2);
    const double expected_t = std::sqrt(3.0) * (s + 1 / s - 2);
    EXPECT_LE(rel_diff(nonconformity_tensor(a, b), expected_m), 1e-8) << s;
    EXPECT_LE(rel_diff(nonconformity_length_form(a, b), expected_t), 1e-8) << s;
    EXPECT_GT(expected_t, last_t);
    last_t = expected_t;
  }
  // The paper's leaf-split threshold 0.2 on T corresponds to a size ratio of about 1.3.
  const double d = nonconformity_length_form(Metric::isotropic(1.0), Metric::isotropic(1.3));
  EXPECT_GT(d, 0.1);
  EXPECT_LT(d, 0.2);
}

}  // namespace
}  // namespace acsmesh
