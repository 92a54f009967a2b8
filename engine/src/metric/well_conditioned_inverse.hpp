#pragma once
// T⁻¹ of a length form by cofactors, for the kernels' fast paths: a few dozen flops against an
// eigendecomposition, and accurate to about eps·κ relative, which well-conditioned metrics (the
// pipeline's are capped at an anisotropy γa, 2 by default) can afford.

#include <Eigen/Core>
#include <Eigen/LU>

namespace acsmesh {

// Largest ‖T‖_F·‖T⁻¹‖_F (an upper bound on κ₂(T) = h_max/h_min) the fast paths accept.
// Their errors grow like eps·κ^1.3 (1e-12 at this bound); beyond it the callers use frames.
constexpr double kFastPathCondition = 1e3;

// inv = T⁻¹ (by cofactors whatever T is); true when T is finite and
// ‖T‖_F·‖T⁻¹‖_F ≤ kFastPathCondition, i.e. when inv is accurate enough for a fast path.
inline bool well_conditioned_inverse(const Eigen::Matrix3d& t, Eigen::Matrix3d& inv) {
  inv = t.inverse();
  const double bound = t.norm() * inv.norm();
  return bound <= kFastPathCondition;  // false for NaN and for a singular t (inf)
}

}  // namespace acsmesh
