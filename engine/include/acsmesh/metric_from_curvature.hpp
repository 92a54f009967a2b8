#pragma once
// Metric from surface curvature, paper eq. (2)–(4) with the authors' anisotropy cap:
// h_i = clamp(γc/κ_i, h_min, h_max) along the principal directions, larger size cut back to
// γa·min, and h3 = γa·min(h1, h2) along the normal. Optional chord-error bound.

#include "acsmesh/metric.hpp"

namespace acsmesh {

// Parameters of curvature sizing. Lengths are absolute; for_diagonal() gives the authors'
// defaults relative to the bounding-box diagonal D.
struct CurvatureSizing {
  double h_min = 1e-4;
  double h_max = 0.5;
  double gamma_c = 0.15;         // edge length per curvature radius
  double gamma_a = 2.0;          // max anisotropy h_max/h_min of one metric (>= 1)
  double chord_tolerance = 0.0;  // max sagitta of an edge on the osculating circle; 0 = off

  // The reference implementation's defaults for a model of bounding-box diagonal d.
  static CurvatureSizing for_diagonal(double d) {
    return CurvatureSizing{1e-4 * d, 0.5 * d, 0.15, 2.0, 0.0};
  }
};

// Throws InputError(kInvalidParameter) naming the parameter if p is not usable:
// 0 < h_min <= h_max, gamma_c > 0, gamma_a >= 1, chord_tolerance >= 0, all finite.
void validate(const CurvatureSizing& p);

// Sizes (h1, h2, h3) along (e1, e2, normal) for principal curvatures k1, k2 (signs ignored).
// Throws InputError(kNonFinite) for NaN/Inf curvature and validates p.
Eigen::Vector3d curvature_sizes(double k1, double k2, const CurvatureSizing& p);

// The metric of curvature_sizes along e1, e2, e3 (e3 the normal). Directions are made
// orthonormal (normal first, then e1 in the tangent plane, e2 = e3 × e1); throws
// InputError(kDegenerate) if they do not span 3-D.
Metric metric_from_curvature(double k1, double k2, const Eigen::Vector3d& e1,
                             const Eigen::Vector3d& e2, const Eigen::Vector3d& e3,
                             const CurvatureSizing& p);

}  // namespace acsmesh
