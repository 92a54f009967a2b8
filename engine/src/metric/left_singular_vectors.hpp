#pragma once
// Left singular vectors and singular values of a 3×3 matrix by one-sided (Hestenes) Jacobi on
// the columns of Aᵀ: plane rotations J make the columns of Aᵀ·J orthogonal, so Aᵀ·J = Z·Σ and
// A = J·Σ·Zᵀ. U = J is a product of rotations (orthogonal to working precision) and σ_i is
// the norm of column i. Backward stable like Eigen's two-sided JacobiSVD, at half its cost
// for 3×3: one rotation per pair instead of a 2×2 SVD, and no right vectors.

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace acsmesh {

struct LeftSingularVectors {
  Eigen::Matrix3d u;      // column i goes with sigma(i)
  Eigen::Vector3d sigma;  // not sorted
};

inline LeftSingularVectors left_singular_vectors(const Eigen::Matrix3d& a) {
  LeftSingularVectors r{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()};
  // Scaled to entries ≤ 1 so that squared column norms and their products neither overflow
  // nor underflow; singular values are homogeneous, so unscale at the end.
  if (!a.allFinite()) {
    r.sigma.setConstant(std::numeric_limits<double>::quiet_NaN());
    return r;
  }
  const double scale = a.cwiseAbs().maxCoeff();
  if (scale == 0.0) return r;
  Eigen::Matrix3d b = a.transpose() / scale;
  Eigen::Vector3d norm2 = b.colwise().squaredNorm().transpose();
  constexpr double eps = std::numeric_limits<double>::epsilon();
  // Convergence is quadratic; 3×3 matrices settle in 4–6 sweeps, the cap only bounds the loop.
  for (int sweep = 0; sweep < 32; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        const double gamma = b.col(p).dot(b.col(q));
        if (!(gamma * gamma > eps * eps * norm2(p) * norm2(q))) continue;
        rotated = true;
        // The rotation that zeroes the (p, q) entry of (Aᵀ·J)ᵀ(Aᵀ·J), smaller angle first.
        const double zeta = (norm2(q) - norm2(p)) / (2.0 * gamma);
        const double t = std::copysign(1.0, zeta) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
        const double c = 1.0 / std::sqrt(1.0 + t * t);
        const double s = c * t;
        norm2(p) -= t * gamma;
        norm2(q) += t * gamma;
        for (int i = 0; i < 3; ++i) {
          const double bp = b(i, p), bq = b(i, q);
          b(i, p) = c * bp - s * bq;
          b(i, q) = s * bp + c * bq;
          const double up = r.u(i, p), uq = r.u(i, q);
          r.u(i, p) = c * up - s * uq;
          r.u(i, q) = s * up + c * uq;
        }
      }
    }
    if (!rotated) break;
  }
  // Norms from the columns, not the updated norm2: the updates accumulate rounding.
  for (int i = 0; i < 3; ++i) r.sigma(i) = scale * b.col(i).norm();
  return r;
}

}  // namespace acsmesh
