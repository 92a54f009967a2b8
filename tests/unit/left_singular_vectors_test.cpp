#include "metric/left_singular_vectors.hpp"

#include "metric_test_support.hpp"

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include <algorithm>
#include <functional>
#include <limits>

namespace acsmesh {
namespace {

using testing::MetricSampler;

// The matrices metric intersection gives it: rotations scaled by diagonals on both sides
// (D1·R·D2, entries spanning up to 1e8), and plain rotations (all σ = 1, every U right).
TEST(LeftSingularVectors, AgreeWithJacobiSvdOnGradedMatrices) {
  MetricSampler rs(901);
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int i = 0; i < 5000; ++i) {
    const double range = i % 4 == 0 ? 1.0 : rs.log_uniform(1.0, 1e4);
    const Eigen::Vector3d d1(rs.log_uniform(1 / range, range), rs.log_uniform(1 / range, range),
                             rs.log_uniform(1 / range, range));
    const Eigen::Vector3d d2(rs.log_uniform(1 / range, range), rs.log_uniform(1 / range, range),
                             rs.log_uniform(1 / range, range));
    const Eigen::Matrix3d a = d1.asDiagonal() * rs.rotation() * d2.asDiagonal();
    const LeftSingularVectors r = left_singular_vectors(a);

    // U is orthogonal, and Uᵀ·A has orthogonal rows whose norms are the σ (A = U·Σ·Vᵀ).
    EXPECT_LE((r.u.transpose() * r.u - Eigen::Matrix3d::Identity()).norm(), 16 * eps) << i;
    const Eigen::Matrix3d rows = r.u.transpose() * a;
    const double scale = a.norm();
    for (int p = 0; p < 3; ++p) {
      EXPECT_LE(std::abs(rows.row(p).norm() - r.sigma(p)), 16 * eps * scale) << i;
      for (int q = p + 1; q < 3; ++q) {
        EXPECT_LE(std::abs(rows.row(p).dot(rows.row(q))), 16 * eps * scale * scale) << i;
      }
    }
    // The same singular values as Eigen's two-sided Jacobi, to backward-stable accuracy.
    Eigen::Vector3d sorted = r.sigma;
    std::sort(sorted.data(), sorted.data() + 3, std::greater<double>());
    const Eigen::Vector3d expected = Eigen::JacobiSVD<Eigen::Matrix3d>(a).singularValues();
    EXPECT_LE((sorted - expected).cwiseAbs().maxCoeff(), 16 * eps * expected(0)) << i;
  }
}

TEST(LeftSingularVectors, ReturnZeroOrNanForDegenerateInput) {
  const LeftSingularVectors zero = left_singular_vectors(Eigen::Matrix3d::Zero());
  EXPECT_EQ(zero.sigma, Eigen::Vector3d::Zero());
  EXPECT_EQ(zero.u, Eigen::Matrix3d::Identity());
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(left_singular_vectors(bad).sigma.array().isNaN().all());
  bad(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(left_singular_vectors(bad).sigma.array().isNaN().all());
  // Rank-deficient: a zero singular value, and U still orthogonal.
  const Eigen::Matrix3d rank_two = Eigen::Vector3d(2.0, 1.0, 0.0).asDiagonal();
  const LeftSingularVectors r = left_singular_vectors(rank_two);
  EXPECT_EQ(r.sigma.minCoeff(), 0.0);
  EXPECT_LE((r.u.transpose() * r.u - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

}  // namespace
}  // namespace acsmesh
