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

// κ(T) = max over unit u of Σ_k |u_k|·‖T⁻¹e_k‖ / ‖T⁻¹u‖ (t_inv = T⁻¹): how much faster the
// size may change along some direction than along the axes when each axis edge is graded in
// its own metric length. √3 for isotropic metrics, up to √3·h_max/h_min for rotated
// anisotropic ones. Closed form: max over the 4 sign patterns s of ‖T·(s_k‖T⁻¹e_k‖)_k‖.
double axis_gradation_factor(const Eigen::Matrix3d& t, const Eigen::Matrix3d& t_inv);

// Fast bound_by_gradation on length forms for smoothing loops, with ta_inv = T_a⁻¹ given (a
// loop reuses it over a's neighbours) and log_beta = ln β. Returns false when b already lies
// inside grown(a) (up to 1e-10 relative: no change worth storing); otherwise writes b ∩ grown(a)
// into out and its extreme sizes into h_lo, h_hi. Uses closed-form 3×3 eigen-solvers (≈4×
// cheaper than intersect()'s SVDs) when b and grown(a) differ in size by less than 1e3 in
// every direction and the result's anisotropy is below 1e3; otherwise intersect().
bool bound_length_form_by_gradation(const Eigen::Matrix3d& ta, const Eigen::Matrix3d& ta_inv,
                                    const Eigen::Matrix3d& tb, const Eigen::Vector3d& e,
                                    double log_beta, Eigen::Matrix3d& out, double& h_lo,
                                    double& h_hi);

}  // namespace acsmesh
