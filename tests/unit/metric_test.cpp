#include "acsmesh/metric.hpp"

#include "metric_test_support.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace acsmesh {
namespace {

using testing::MetricSampler;
using testing::rel_diff;
using testing::tol_for;

constexpr int kCases = 2000;

double rel_norm_diff(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).norm() / std::max(a.norm(), b.norm());
}

TEST(Metric, SizesAndDirectionsRoundTripThroughTheLengthForm) {
  MetricSampler rs(201);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d h = rs.sizes(i % 2 ? 1e8 : 100.0);
    const Eigen::Matrix3d r = rs.rotation();
    const Metric m = Metric::from_sizes(h, r);
    const MetricFrame f = m.frame();
    // Sizes ascending, each within eps·kappa of the request (what the stored T determines).
    const double tol = tol_for(h(2) / h(0));
    for (int d = 0; d < 3; ++d) EXPECT_LE(rel_diff(f.sizes(d), h(d)), tol) << "case " << i;
    EXPECT_LE(f.sizes(0), f.sizes(1));
    EXPECT_LE(f.sizes(1), f.sizes(2));
    EXPECT_NEAR(f.directions.determinant(), 1.0, 1e-12);
    EXPECT_LE((f.directions.transpose() * f.directions - Eigen::Matrix3d::Identity()).norm(),
              1e-13);
    // The frame rebuilds the same T to 1e-12 in norm.
    EXPECT_LE(
        rel_norm_diff(Metric::from_sizes(f.sizes, f.directions).length_form(), m.length_form()),
        1e-12)
        << "case " << i;
    // Along each requested direction the size is the requested one.
    for (int d = 0; d < 3; ++d) {
      const Eigen::Vector3d td = m.length_form() * r.col(d);
      EXPECT_LE((td - h(d) * r.col(d)).norm(), 1e-12 * h(2));
    }
  }
}

TEST(Metric, TensorIsTheInverseSquareOfTheLengthForm) {
  MetricSampler rs(202);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d h = rs.sizes(1e8);
    const Eigen::Matrix3d r = rs.rotation();
    const Metric m = Metric::from_sizes(h, r);
    const Eigen::Matrix3d expected = r * h.cwiseInverse().cwiseAbs2().asDiagonal() * r.transpose();
    // The rounded entries of T fix its smallest size to eps·h_max only; M inherits that
    // relative error (eps·kappa), which is 1e-12 or better up to kappa ~ 1e4.
    const double tol = tol_for(testing::spread(m));
    EXPECT_LE(rel_norm_diff(m.tensor(), expected), tol) << "case " << i;
    // M → T → M keeps |M| to the same bound for every anisotropy, and stays SPD even where M's
    // smallest eigenvalue is below its own rounding (kappa(T) > 6.7e7).
    const Metric back = Metric::from_tensor(m.tensor());
    ASSERT_EQ(back.problem(), "") << "case " << i;
    EXPECT_LE(rel_norm_diff(back.tensor(), m.tensor()), tol) << "case " << i;
  }
}

TEST(Metric, LengthFormRoundTripsThroughTheTensorWhenWellConditioned) {
  // T → M squares the condition number, so T → M → T is exact to 1e-12 only while kappa(T)² is
  // moderate; beyond, the bound is eps·kappa² (docs/metric.md).
  MetricSampler rs(203);
  for (int i = 0; i < kCases; ++i) {
    const double max_ratio = i % 2 ? 1e4 : 10.0;
    const Metric m = rs.metric(max_ratio);
    const Metric back = Metric::from_tensor(m.tensor());
    const double kappa = testing::spread(m);
    const double tol = std::max(1e-12, 64 * std::numeric_limits<double>::epsilon() * kappa * kappa);
    EXPECT_LE(rel_norm_diff(back.length_form(), m.length_form()), tol) << "case " << i;
    const Eigen::Vector3d h = m.sizes();
    const Eigen::Vector3d hb = back.sizes();
    for (int d = 0; d < 3; ++d) EXPECT_LE(rel_diff(hb(d), h(d)), tol);
  }
}

TEST(Metric, InverseLengthFormInvertsTheLengthForm) {
  MetricSampler rs(204);
  for (int i = 0; i < kCases; ++i) {
    const Metric m = rs.metric(1e4);
    const Eigen::Matrix3d p = m.inverse_length_form() * m.length_form();
    EXPECT_LE((p - Eigen::Matrix3d::Identity()).norm(), tol_for(testing::spread(m)));
  }
}

TEST(Metric, IsotropicAsksTheSameSizeEverywhere) {
  const Metric m = Metric::isotropic(0.25);
  const Eigen::Vector3d h = m.sizes();
  EXPECT_DOUBLE_EQ(h(0), 0.25);
  EXPECT_DOUBLE_EQ(h(2), 0.25);
  EXPECT_DOUBLE_EQ(m.tensor()(1, 1), 16.0);
  EXPECT_EQ(Metric().length_form(), Eigen::Matrix3d::Identity());
}

TEST(Metric, SpdProblemNamesWhatIsWrong) {
  EXPECT_EQ(spd_problem(Eigen::Matrix3d::Identity()), "");
  EXPECT_EQ(spd_problem(Eigen::Vector3d(1e-8, 1, 1e8).asDiagonal().toDenseMatrix()), "");
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(spd_problem(nan).find("NaN"), std::string::npos);
  Eigen::Matrix3d inf = Eigen::Matrix3d::Identity();
  inf(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_NE(spd_problem(inf).find("infinite"), std::string::npos);
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 0.1;
  EXPECT_NE(spd_problem(asym).find("symmetric"), std::string::npos);
  EXPECT_NE(spd_problem(Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix()).find("positive"),
            std::string::npos);
  EXPECT_NE(spd_problem(Eigen::Vector3d(1, 0, 1).asDiagonal().toDenseMatrix()).find("positive"),
            std::string::npos);
  EXPECT_NE(spd_problem(Eigen::Matrix3d::Zero()).find("zero"), std::string::npos);
  // Symmetric within tolerance is accepted.
  Eigen::Matrix3d near = Eigen::Matrix3d::Identity();
  near(0, 1) = 1e-14;
  EXPECT_EQ(spd_problem(near), "");
  EXPECT_EQ(Metric::isotropic(2.0).problem(), "");
}

// spd_problem accepts at once what a shifted pivot test proves positive definite and asks the
// eigen solver about the rest: near its 1e-8 shift, on either side, the answers must be the
// eigenvalue's (rotated, so that no diagonal entry gives the answer away).
TEST(Metric, SpdProblemJudgesNearlySingularMatricesByTheirSmallestEigenvalue) {
  testing::MetricSampler rs(121);
  for (int i = 0; i < 2000; ++i) {
    const double smallest = (i % 2 ? 1.0 : -1.0) * rs.log_uniform(1e-14, 1e-6);
    const Eigen::Matrix3d r = rs.rotation();
    Eigen::Matrix3d a =
        r * Eigen::Vector3d(smallest, rs.log_uniform(1e-3, 1.0), 1.0).asDiagonal() * r.transpose();
    a = 0.5 * (a + a.transpose()).eval();
    const bool valid = spd_problem(a).empty();
    // Rounding of the rotated matrix blurs eigenvalues within ~1e-15 of 0; judge beyond that.
    if (std::abs(smallest) > 1e-13) {
      EXPECT_EQ(valid, smallest > 0.0) << "case " << i;
    }
  }
}

}  // namespace
}  // namespace acsmesh
