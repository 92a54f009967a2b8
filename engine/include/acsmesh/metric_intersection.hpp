#pragma once
// Metric intersection M1 ∩ M2: the largest metric (in the sense of its unit ball) whose unit
// ball lies inside both unit balls, i.e. it asks in every direction for a size no larger than
// either input. Simultaneous reduction in its symmetric form (DESIGN §4).

#include "acsmesh/metric.hpp"

namespace acsmesh {

// M1 ∩ M2 = M1^(1/2)·Q·max(1,Λ)·Qᵀ·M1^(1/2) with M1^(-1/2)·M2·M1^(-1/2) = Q·Λ·Qᵀ, evaluated
// through factors so that nothing squares a condition number (docs/metric.md). Metrics with
// h_max/h_min up to ~1e3 take a fast path on the length forms; others are reduced in M1's
// eigenframe, which stays accurate at any anisotropy.
Metric intersect(const Metric& m1, const Metric& m2);

// True when σmax(x)² < bound_squared, i.e. bound_squared·I − xᵀx is positive definite (by
// ldlt_pivots_positive). False for a non-finite x.
inline bool largest_singular_value_squared_below(const Eigen::Matrix3d& x, double bound_squared) {
  return ldlt_pivots_positive(bound_squared * Eigen::Matrix3d::Identity() - x.transpose() * x);
}

// True when inner's unit ball lies inside outer's (inner asks for no larger size than outer in
// any direction), decided with a safety margin of 1e-6: σmax(T_outer⁻¹·T_inner) ≤ 1 − 1e-6.
// Then outer ∩ inner = inner exactly; intersect() uses it as its fast path.
bool metric_contains(const Metric& outer, const Metric& inner);

}  // namespace acsmesh
