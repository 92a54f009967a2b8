#include "acsmesh/metric_from_curvature.hpp"

#include "acsmesh/input_error.hpp"
#include "acsmesh/metric_length.hpp"
#include "metric_test_support.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace acsmesh {
namespace {

using testing::MetricSampler;
using testing::rel_diff;

// An orthonormal frame (e1, e2, n) from a random rotation.
struct Frame {
  Eigen::Vector3d e1, e2, n;
};
Frame random_frame(MetricSampler& rs) {
  const Eigen::Matrix3d r = rs.rotation();
  return {r.col(0), r.col(1), r.col(2)};
}

TEST(MetricFromCurvature, SphereGetsGammaCTimesRadiusClamped) {
  MetricSampler rs(801);
  const CurvatureSizing p = CurvatureSizing::for_diagonal(1.0);  // h in [1e-4, 0.5]
  for (int i = 0; i < 500; ++i) {
    const double r = rs.log_uniform(1e-5, 1e3);
    const Frame f = random_frame(rs);
    const Metric m = metric_from_curvature(1 / r, 1 / r, f.e1, f.e2, f.n, p);
    const double h = std::clamp(0.15 * r, 1e-4, 0.5);
    const double tol = 1e-12;
    // Isotropic in the tangent plane, γa·h along the normal.
    for (int k = 0; k < 4; ++k) {
      const double a = rs.uniform(0, 2 * M_PI);
      const Eigen::Vector3d t = std::cos(a) * f.e1 + std::sin(a) * f.e2;
      EXPECT_LE(rel_diff(directional_size(m, t), h), tol) << "r = " << r;
    }
    EXPECT_LE(rel_diff(directional_size(m, f.n), 2.0 * h), tol) << "r = " << r;
  }
}

TEST(MetricFromCurvature, CylinderAxisIsHmaxThenAnisotropyCapped) {
  MetricSampler rs(802);
  CurvatureSizing p;
  p.h_min = 1e-3;
  p.h_max = 1.0;
  p.gamma_c = 0.2;
  p.gamma_a = 3.0;
  for (int i = 0; i < 500; ++i) {
    const double r = rs.log_uniform(1e-3, 100.0);
    const Frame f = random_frame(rs);
    // κ1 = 1/r around the cylinder (e1), κ2 = 0 along the axis (e2); sign must not matter.
    const Metric m = metric_from_curvature(-1 / r, 0.0, f.e1, f.e2, f.n, p);
    const double h_around = std::clamp(0.2 * r, 1e-3, 1.0);
    const double h_axis = std::min(1.0, 3.0 * h_around);
    EXPECT_LE(rel_diff(directional_size(m, f.e1), h_around), 1e-12);
    EXPECT_LE(rel_diff(directional_size(m, f.e2), h_axis), 1e-12);
    EXPECT_LE(rel_diff(directional_size(m, f.n), 3.0 * h_around), 1e-12);
  }
}

TEST(MetricFromCurvature, SizesObeyTheBoundsAndAnisotropyCap) {
  MetricSampler rs(803);
  for (int i = 0; i < 2000; ++i) {
    CurvatureSizing p = CurvatureSizing::for_diagonal(rs.log_uniform(1e-2, 1e2));
    p.gamma_a = rs.uniform(1.0, 5.0);
    const double k1 = rs.log_uniform(1e-6, 1e6), k2 = i % 5 ? rs.log_uniform(1e-6, 1e6) : 0.0;
    const Eigen::Vector3d h = curvature_sizes(k1, k2, p);
    const double hmin = std::min(h(0), h(1));
    EXPECT_GE(hmin, p.h_min);
    EXPECT_LE(std::max(h(0), h(1)), p.h_max);
    EXPECT_DOUBLE_EQ(h(2), p.gamma_a * hmin);                         // eq. (3)
    EXPECT_LE(h.maxCoeff() / h.minCoeff(), p.gamma_a * (1 + 1e-12));  // eq. (4)
    // The more curved direction never gets the larger size.
    if (k1 > k2) {
      EXPECT_LE(h(0), h(1));
    }
    // Never coarser than eq. (2) before the cap.
    EXPECT_LE(h(0), std::clamp(p.gamma_c / k1, p.h_min, p.h_max) * (1 + 1e-15));
  }
}

TEST(MetricFromCurvature, ChordToleranceBoundsTheSagitta) {
  CurvatureSizing p = CurvatureSizing::for_diagonal(10.0);
  p.gamma_c = 10.0;  // curvature rule alone would be coarse
  p.gamma_a = 1e3;
  p.chord_tolerance = 1e-3;
  for (double r : {0.1, 1.0, 3.0}) {
    const Eigen::Vector3d h = curvature_sizes(1 / r, 1 / r, p);
    const double sagitta = r - std::sqrt(r * r - h(0) * h(0) / 4);  // exact on the circle
    EXPECT_LE(sagitta, p.chord_tolerance * 1.01) << r;
    EXPECT_GE(sagitta, p.chord_tolerance * 0.99) << r;  // the bound is what limits h here
  }
}

TEST(MetricFromCurvature, OrthonormalizesSloppyDirections) {
  MetricSampler rs(804);
  const CurvatureSizing p = CurvatureSizing::for_diagonal(1.0);
  for (int i = 0; i < 200; ++i) {
    const Frame f = random_frame(rs);
    const Eigen::Vector3d e1 = 3.0 * f.e1 + 0.1 * f.n;  // not unit, not tangent
    const Eigen::Vector3d e2 = f.e2 + 0.05 * f.e1;
    const Metric m = metric_from_curvature(10.0, 1.0, e1, e2, 2.0 * f.n, p);
    EXPECT_EQ(m.problem(), "");
    EXPECT_LE(rel_diff(directional_size(m, f.e1), 0.015), 1e-12);
    EXPECT_LE(rel_diff(directional_size(m, f.n), 0.03), 1e-12);
    // e1 along the normal: the tangent frame comes from e2 instead.
    const Metric m2 = metric_from_curvature(10.0, 1.0, f.n, f.e2, f.n, p);
    EXPECT_LE(rel_diff(directional_size(m2, f.e2), 0.03), 1e-12);
  }
}

TEST(MetricFromCurvature, RejectsBadParametersWithClearMessages) {
  const auto expect_error = [](CurvatureSizing p, const std::string& param,
                               const std::string& words) {
    try {
      validate(p);
      ADD_FAILURE() << "accepted bad " << param;
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), InputError::Kind::kInvalidParameter);
      EXPECT_EQ(e.location(), param);
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const CurvatureSizing ok = CurvatureSizing::for_diagonal(2.0);
  EXPECT_NO_THROW(validate(ok));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CurvatureSizing p = ok;
  p.h_min = 0;
  expect_error(p, "h_min", "positive");
  p = ok;
  p.h_min = nan;
  expect_error(p, "h_min", "finite");
  p = ok;
  p.h_max = inf;
  expect_error(p, "h_max", "finite");
  p = ok;
  p.h_min = 2 * p.h_max;
  expect_error(p, "h_min", "exceeds h_max");
  p = ok;
  p.gamma_c = -0.1;
  expect_error(p, "gamma_c", "positive");
  p = ok;
  p.gamma_a = 0.5;
  expect_error(p, "gamma_a", ">= 1");
  p = ok;
  p.chord_tolerance = -1;
  expect_error(p, "chord_tolerance", ">= 0");
  EXPECT_THROW(curvature_sizes(nan, 1.0, ok), InputError);
  const Eigen::Vector3d z = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::UnitX();
  try {
    metric_from_curvature(1.0, 1.0, x, x, x, ok);
    ADD_FAILURE() << "accepted parallel directions";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::kDegenerate);
  }
  EXPECT_THROW(metric_from_curvature(1.0, 1.0, x, x, z, ok), InputError);
}

}  // namespace
}  // namespace acsmesh
