#pragma once
// When a length form's cofactor inverse (a few dozen flops against an eigendecomposition,
// accurate to about eps·κ relative) is good enough for the metric kernels' fast paths: for
// well-conditioned metrics, as the pipeline's are (anisotropy capped at γa, 2 by default).

#include <Eigen/Core>

namespace acsmesh {

// Largest ‖T‖_F·‖T⁻¹‖_F (an upper bound on κ₂(T) = h_max/h_min) the fast paths accept.
// Their errors grow faster than eps·κ (~4e-12 at this bound against the graded frame path,
// 1e-10 at 1e4, O(1) at 1e8: docs/metric.md); beyond it the callers use frames.
constexpr double kFastPathCondition = 1e3;

// True when T⁻¹ = t_inverse (by cofactors: t.inverse()) is accurate enough for a fast path:
// T finite and ‖T‖_F·‖T⁻¹‖_F ≤ kFastPathCondition. False for NaN and for a singular T (inf).
inline bool well_conditioned(const Eigen::Matrix3d& t, const Eigen::Matrix3d& t_inverse) {
  return t.norm() * t_inverse.norm() <= kFastPathCondition;
}

}  // namespace acsmesh
