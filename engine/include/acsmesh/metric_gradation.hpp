#pragma once
// Gradation of a metric field between two points: how fast the requested size changes per unit
// metric length, and the growth bound that gradation smoothing applies (docs/metric.md).

#include "acsmesh/metric.hpp"

namespace acsmesh {

// g = exp(max_u |ln(h_a(u)/h_b(u))| / ℓ_ab): the largest directional size ratio of the two
// metrics per unit metric length of the segment (ℓ_ab by edge_length_linear). For a size that
// grows linearly in space with slope s, g = exp(s); 1 for equal metrics; +inf for different
// metrics at the same point.
double gradation(const Eigen::Vector3d& xa, const Metric& a, const Eigen::Vector3d& xb,
                 const Metric& b);

// ln of gradation(): the size slope itself; does not overflow for steep size jumps.
double log_gradation(const Eigen::Vector3d& xa, const Metric& a, const Eigen::Vector3d& xb,
                     const Metric& b);

// a grown over the vector e with ratio beta: T_a·(1 + ℓ_a(e)·ln β) — the sizes reachable from a
// at distance e when the size slope is at most ln β (Alauzet's metric-space h-correction).
Metric grown_metric(const Metric& a, const Eigen::Vector3d& e, double beta);

// b ∩ grown_metric(a, xb − xa, beta): b no coarser than a allows at xb with ratio beta (> 1).
// It only refines b, and is exact for isotropic metrics: h_b' = min(h_b, h_a + ln β·|xb − xa|).
Metric bound_by_gradation(const Eigen::Vector3d& xa, const Metric& a, const Eigen::Vector3d& xb,
                          const Metric& b, double beta);

}  // namespace acsmesh
