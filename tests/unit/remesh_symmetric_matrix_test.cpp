// SymmetricMatrix3d, the remesh vertices' T⁻¹ in six entries: it gives back the matrix it was
// made from and rounds its products and means as that Matrix3d's did, so that storing T⁻¹ this
// way changes no output.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "acsmesh/metric.hpp"
#include "remesh/symmetric_matrix.hpp"

namespace acsmesh {
namespace {

using remesh_ops::SymmetricMatrix3d;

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

TEST(SymmetricMatrix3d, GivesBackTheSymmetricMatrixItWasMadeFrom) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Matrix3d m = random_tinv(rng);
    ASSERT_TRUE(m == m.transpose());
    EXPECT_TRUE(SymmetricMatrix3d(m).full() == m) << m;
  }
  EXPECT_TRUE(SymmetricMatrix3d().full() == Eigen::Matrix3d::Identity());
}

TEST(SymmetricMatrix3d, ProductsAndMeansRoundAsTheFullMatricesDo) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d a = random_tinv(rng), b = random_tinv(rng), c = random_tinv(rng);
    const Eigen::Vector3d v(coordinate(rng), coordinate(rng), coordinate(rng));
    // Bit for bit, not within a tolerance: any other summation order differs in the last bit
    // for about a third of these.
    ASSERT_TRUE(SymmetricMatrix3d(a) * v == a * v);
    const Eigen::Matrix3d mean = (a + b + c) / 3.0;
    ASSERT_TRUE(
        SymmetricMatrix3d::mean(SymmetricMatrix3d(a), SymmetricMatrix3d(b), SymmetricMatrix3d(c))
            .full() == mean);
  }
}

}  // namespace
}  // namespace acsmesh
