// PackedSymmetricMatrix3, the remesh vertices' T⁻¹ in six float entries scaled by a power of
// two: it gives back the matrix it was made from to float rounding at any scale of the double
// range, and its products and means are those of the matrix it gives back.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>

#include "acsmesh/metric.hpp"
#include "remesh/packed_symmetric_matrix.hpp"

namespace acsmesh {
namespace {

using remesh_ops::PackedSymmetricMatrix3;

// T⁻¹ of an anisotropic metric with sizes up to 1:1000 in a random frame, symmetrised as
// RemeshState::tinv_at does.
Eigen::Matrix3d random_tinv(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0), size(1e-3, 1.0);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d inv =
      Metric::from_sizes(size(rng), size(rng), size(rng), r).length_form().inverse();
  return 0.5 * (inv + inv.transpose());
}

// Each entry within float's 2^-24 of the matrix's largest entry, whatever its scale: the
// engine admits bounding-box diagonals from 1e-64 to 1e64, and T⁻¹ scales as 1/size.
void expect_packed_close(const Eigen::Matrix3d& m) {
  const Eigen::Matrix3d back = PackedSymmetricMatrix3(m).full();
  EXPECT_TRUE(back == back.transpose());
  const double largest = m.cwiseAbs().maxCoeff();
  EXPECT_LE((back - m).cwiseAbs().maxCoeff(), std::ldexp(largest, -24)) << m;
  EXPECT_GT((back - m).cwiseAbs().maxCoeff(), 0.0) << "not rounded at all: " << m;
}

TEST(PackedSymmetricMatrix3, GivesBackTheSymmetricMatrixToFloatRoundingAtAnyScale) {
  std::mt19937_64 rng(7);
  for (double scale : {1.0, 1e-70, 1e70, 1e-300, 1e300}) {
    for (int i = 0; i < 100; ++i) {
      const Eigen::Matrix3d m = scale * random_tinv(rng);
      ASSERT_TRUE(m == m.transpose());
      expect_packed_close(m);
    }
  }
  EXPECT_TRUE(PackedSymmetricMatrix3().full() == Eigen::Matrix3d::Identity());
  EXPECT_TRUE(PackedSymmetricMatrix3(Eigen::Matrix3d::Zero()).full() == Eigen::Matrix3d::Zero());
}

TEST(PackedSymmetricMatrix3, ProductsAndMeansAreThoseOfTheFullMatrices) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const PackedSymmetricMatrix3 a(random_tinv(rng)), b(random_tinv(rng)), c(random_tinv(rng));
    const Eigen::Vector3d v(coordinate(rng), coordinate(rng), coordinate(rng));
    const Eigen::Vector3d full = a.full() * v;
    ASSERT_LE((a * v - full).norm(), 1e-15 * a.full().norm() * v.norm()) << full.transpose();
    ASSERT_TRUE(PackedSymmetricMatrix3::mean(a, b, c) == (a.full() + b.full() + c.full()) / 3.0);
  }
}

// A non-finite T⁻¹ (a metric the control space could not give) stays non-finite: the checks
// that read it then fail instead of passing on a made-up value.
TEST(PackedSymmetricMatrix3, KeepsANonFiniteEntryNonFinite) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(PackedSymmetricMatrix3(m).full()(1, 1)));
  m(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(PackedSymmetricMatrix3(m).full().allFinite());
}

}  // namespace
}  // namespace acsmesh
