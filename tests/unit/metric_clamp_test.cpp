#include "acsmesh/metric_clamp.hpp"

#include "acsmesh/metric_length.hpp"
#include "metric_test_support.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace acsmesh {
namespace {

using testing::MetricSampler;
using testing::rel_diff;

TEST(MetricClamp, AnisotropyCapCutsTheLargerSizesBack) {
  MetricSampler rs(501);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d h = rs.sizes(1e4);
    const Eigen::Matrix3d r = rs.rotation();
    const double gamma = rs.uniform(1.0, 10.0);
    const Metric m = Metric::from_sizes(h, r);
    const Metric c = clamp_anisotropy(m, gamma);
    const double tol = testing::tol_for(h(2) / h(0));
    for (int d = 0; d < 3; ++d) {
      EXPECT_LE(rel_diff(directional_size(c, r.col(d)), std::min(h(d), gamma * h(0))), tol);
    }
    const Eigen::Vector3d hc = c.sizes();
    EXPECT_LE(hc(2) / hc(0), gamma * (1 + 1e-9));
    // Only refines: never a larger size than asked in any direction.
    const Eigen::Vector3d u = rs.unit_vector();
    EXPECT_LE(directional_size(c, u), directional_size(m, u) * (1 + tol));
  }
  const Metric iso = Metric::isotropic(3.0);
  EXPECT_EQ(clamp_anisotropy(iso, 1.0), iso);
  EXPECT_THROW(clamp_anisotropy(iso, 0.5), std::invalid_argument);
}

TEST(MetricClamp, SizeClampBoundsEverySize) {
  MetricSampler rs(502);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d h = rs.sizes(1e8);
    const Eigen::Matrix3d r = rs.rotation();
    const double lo = rs.log_uniform(1e-4, 1.0), hi = lo * rs.log_uniform(1.0, 1e4);
    const Metric c = clamp_sizes(Metric::from_sizes(h, r), lo, hi);
    for (int d = 0; d < 3; ++d) {
      EXPECT_LE(rel_diff(directional_size(c, r.col(d)), std::clamp(h(d), lo, hi)),
                testing::tol_for(h(2) / h(0)));  // the input's conditioning limits its frame
    }
  }
  EXPECT_THROW(clamp_sizes(Metric(), 2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(clamp_sizes(Metric(), 0.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace acsmesh
