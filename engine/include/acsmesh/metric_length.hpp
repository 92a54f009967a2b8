#pragma once
// Lengths measured in a metric: of a vector, the size asked along a direction, and of an edge
// whose end points carry different metrics (docs/metric.md, "edge length").

#include "acsmesh/metric.hpp"

namespace acsmesh {

// Metric length |T⁻¹v| of the vector v (1 means "v is exactly as long as requested").
double metric_length(const Metric& m, const Eigen::Vector3d& v);

// Size h(u) = 1/|T⁻¹û| the metric asks for along the direction of u (u need not be unit).
double directional_size(const Metric& m, const Eigen::Vector3d& u);

// Edge length with one metric at the midpoint, T_mid = (T_a + T_b)/2 (the authors' rule).
double edge_length_midpoint(const Metric& a, const Metric& b, const Eigen::Vector3d& e);

// Edge length exact when the size along e varies linearly from end a to end b, as it does
// for T interpolated linearly (the octree's default) between isotropic or coaxial metrics:
// L = ℓa·ℓb·ln(ℓa/ℓb)/(ℓa − ℓb), with ℓa, ℓb the lengths of e in the end metrics.
double edge_length_linear(const Metric& a, const Metric& b, const Eigen::Vector3d& e);

// Edge length exact when the size varies geometrically, as for log-Euclidean interpolation
// (Loseille–Löhner): L = (ℓa − ℓb)/ln(ℓa/ℓb).
double edge_length_geometric(const Metric& a, const Metric& b, const Eigen::Vector3d& e);

// The two closed forms from end-point lengths la, lb > 0 (stable when la ≈ lb).
double linear_size_edge_length(double la, double lb);
double geometric_size_edge_length(double la, double lb);

}  // namespace acsmesh
