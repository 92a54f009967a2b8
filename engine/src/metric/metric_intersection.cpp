#include "acsmesh/metric_intersection.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "fast_path_condition.hpp"
#include "left_singular_vectors.hpp"

#include <algorithm>
#include <cmath>

namespace acsmesh {

namespace {

// metric_contains with T_outer⁻¹ given. Closed-form 3×3 work only (~0.1 µs against ~1 µs for
// the full intersection): the cofactor inverse and the pivots are accurate to far better than
// the margin for the size ratios the engine admits (h_max/h_min ≤ 1e8 gives errors ~1e-8
// relative).
bool contains(const Eigen::Matrix3d& outer_inverse, const Metric& inner) {
  const Eigen::Matrix3d x = outer_inverse * inner.length_form();
  return largest_singular_value_squared_below(x, (1.0 - 1e-6) * (1.0 - 1e-6));
}

// The graded form, accurate for any anisotropy: in the frame of M1 with sizes scaled around 1
// (so that 1/h and products of sizes stay far from overflow even for absurd units;
// intersection is homogeneous, so unscale at the end).
Metric intersect_in_frames(const MetricFrame& f1, const MetricFrame& f2) {
  const double hi = std::max(f1.sizes(2), f2.sizes(2));
  const double lo = std::min(f1.sizes(0), f2.sizes(0));
  const double s = 1.0 / std::sqrt(hi * lo);
  const Eigen::Vector3d h1 = s * f1.sizes;
  const Eigen::Vector3d h2 = s * f2.sizes;

  // In the frame of M1: M1^(-1/2) = diag(h1), and M1^(-1/2)·M2^(1/2) = diag(h1)·C·diag(1/h2)·R2ᵀ
  // with C = R1ᵀ·R2 orthogonal. Its SVD A = U·Σ·Vᵀ gives M1^(-1/2)·M2·M1^(-1/2) = U·Σ²·Uᵀ
  // without forming the product (which would square the condition number). A is an orthogonal
  // matrix scaled by diagonals on both sides, for which two-sided Jacobi SVD is accurate.
  const Eigen::Matrix3d c = f1.directions.transpose() * f2.directions;
  const Eigen::Matrix3d a = h1.asDiagonal() * c * h2.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd_a(a, Eigen::ComputeFullU);
  const Eigen::Vector3d& sigma = svd_a.singularValues();

  // (M1 ∩ M2)⁻¹ = diag(h1)·U·min(1, Σ⁻²)·Uᵀ·diag(h1) = K·Kᵀ, so its length form is (K·Kᵀ)^(1/2)
  // = W·S·Wᵀ from the SVD K = W·S·Zᵀ; again no squaring.
  Eigen::Vector3d shrink;
  for (int i = 0; i < 3; ++i) shrink(i) = sigma(i) > 1.0 ? 1.0 / sigma(i) : 1.0;
  const Eigen::Matrix3d k = h1.asDiagonal() * svd_a.matrixU() * shrink.asDiagonal();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd_k(k, Eigen::ComputeFullU);
  const Eigen::Matrix3d& w = svd_k.matrixU();
  const Eigen::Matrix3d t_local = w * svd_k.singularValues().asDiagonal() * w.transpose();

  const Eigen::Matrix3d t = f1.directions * t_local * f1.directions.transpose() / s;
  return Metric::from_length_form(t);
}

// The same reduction on the length forms themselves, for well-conditioned metrics: no
// eigendecomposition, and one-sided Jacobi instead of two-sided. Not graded, so its errors
// grow with the anisotropy of either metric (see kFastPathCondition).
Metric intersect_length_forms(const Eigen::Matrix3d& t1, const Eigen::Matrix3d& t2_inverse) {
  // M1^(-1/2)·M2·M1^(-1/2) = A·Aᵀ with A = T1·T2⁻¹; the SVD A = U·Σ·Vᵀ gives its eigenvectors U
  // and eigenvalues Σ², and (M1 ∩ M2)⁻¹ = T1·U·min(1, Σ⁻²)·Uᵀ·T1 = K·Kᵀ, whose root is W·S·Wᵀ
  // from the SVD K = W·S·Zᵀ.
  const LeftSingularVectors a = left_singular_vectors(t1 * t2_inverse);
  Eigen::Vector3d shrink;
  for (int i = 0; i < 3; ++i) shrink(i) = a.sigma(i) > 1.0 ? 1.0 / a.sigma(i) : 1.0;
  const LeftSingularVectors k = left_singular_vectors(t1 * a.u * shrink.asDiagonal());
  return Metric::from_length_form(k.u * k.sigma.asDiagonal() * k.u.transpose());
}

}  // namespace

bool metric_contains(const Metric& outer, const Metric& inner) {
  return contains(outer.length_form().inverse(), inner);
}

Metric intersect(const Metric& m1, const Metric& m2) {
  // m1 == m2 gives exact idempotence, and is a cheap common case; one metric inside the
  // other is the common case in gradation smoothing and insertion.
  if (m1 == m2) return m1;
  const Eigen::Matrix3d t2_inverse = m2.length_form().inverse();
  if (contains(t2_inverse, m1)) return m1;
  const Eigen::Matrix3d t1_inverse = m1.length_form().inverse();
  if (contains(t1_inverse, m2)) return m2;
  if (well_conditioned(m1.length_form(), t1_inverse) &&
      well_conditioned(m2.length_form(), t2_inverse)) {
    return intersect_length_forms(m1.length_form(), t2_inverse);
  }
  return intersect_in_frames(m1.frame(), m2.frame());
}

}  // namespace acsmesh
