#pragma once
// Shape measures of one triangle, Euclidean or in a metric: α = 4√3·A/Σℓ² (Jurczyk's quality:
// 1 for equilateral, 0 for degenerate) and angles. Shared by the quality report and the
// remesher's flip and collapse tests.

#include <Eigen/Core>

#include <array>

#include "acsmesh/metric.hpp"

namespace acsmesh {

// Euclidean α = 4√3·A/(ℓ1² + ℓ2² + ℓ3²); 0 for a zero-length triangle.
double alpha_quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// α in a metric: edge vectors mapped by T⁻¹ (inverse_length_form) before measuring.
double metric_alpha_quality(const Eigen::Matrix3d& inverse_length_form, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// α in the metric m (see above).
double metric_alpha_quality(const Metric& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c);

// Interior angles in radians at a, b and c (0 at a corner with a zero-length side).
std::array<double, 3> triangle_angles(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c);

}  // namespace acsmesh
