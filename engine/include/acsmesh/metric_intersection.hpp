#pragma once
// Metric intersection M1 ∩ M2: the largest metric (in the sense of its unit ball) whose unit
// ball lies inside both unit balls, i.e. it asks in every direction for a size no larger than
// either input. Simultaneous reduction in its symmetric form (DESIGN §4).

#include "acsmesh/metric.hpp"

namespace acsmesh {

// M1 ∩ M2 = M1^(1/2)·Q·max(1,Λ)·Qᵀ·M1^(1/2) with M1^(-1/2)·M2·M1^(-1/2) = Q·Λ·Qᵀ, evaluated
// through factors so that nothing squares a condition number (docs/metric.md).
Metric intersect(const Metric& m1, const Metric& m2);

// The two halves of intersect(), for a caller that intersects one metric with many and keeps
// its frame (INT insertion: one source, up to 27 nodes). intersect(m1, m2) is exactly
// intersect_trivially(m1, m2, out) ? out : intersect_crossing(m1.frame(), m2.frame()).
// True when m1 ∩ m2 is one of them (equal, or one inside the other); `out` then holds it.
bool intersect_trivially(const Metric& m1, const Metric& m2, Metric& out);
// M1 ∩ M2 from the two frames, for metrics neither of which contains the other.
Metric intersect_crossing(const MetricFrame& f1, const MetricFrame& f2);

// True when σmax(x)² < bound_squared, i.e. bound_squared·I − xᵀx is positive definite, decided
// by the three pivots of its LDLᵀ factorization: closed form, no eigenvalue (whose closed form
// costs trigonometric calls). False for a non-finite x.
inline bool largest_singular_value_squared_below(const Eigen::Matrix3d& x, double bound_squared) {
  const Eigen::Matrix3d a = bound_squared * Eigen::Matrix3d::Identity() - x.transpose() * x;
  const double d0 = a(0, 0);
  if (!(d0 > 0.0)) return false;
  const double l10 = a(1, 0) / d0, l20 = a(2, 0) / d0;
  const double d1 = a(1, 1) - l10 * a(1, 0);
  if (!(d1 > 0.0)) return false;
  const double a21 = a(2, 1) - l20 * a(1, 0);
  const double d2 = a(2, 2) - l20 * a(2, 0) - a21 * a21 / d1;
  return d2 > 0.0;
}

// True when inner's unit ball lies inside outer's (inner asks for no larger size than outer in
// any direction), decided with a safety margin of 1e-6: σmax(T_outer⁻¹·T_inner) ≤ 1 − 1e-6.
// Then outer ∩ inner = inner exactly; intersect() uses it as its fast path.
bool metric_contains(const Metric& outer, const Metric& inner);

}  // namespace acsmesh
