#include "acsmesh/triangle_quality.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace acsmesh {
namespace {

// α from two edge vectors u = b - a, v = c - a (the third is v - u).
double alpha_from_edges(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  const double l2 = u.squaredNorm() + v.squaredNorm() + (v - u).squaredNorm();
  if (!(l2 > 0)) return 0;
  // 4√3·A with A = |u × v| / 2.
  return 2.0 * std::sqrt(3.0) * u.cross(v).norm() / l2;
}

// Angle between u and v, robust near 0 and π (atan2 of |u×v| and u·v).
double angle_between(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  const double c = u.cross(v).norm(), d = u.dot(v);
  if (c == 0 && d == 0) return 0;
  return std::atan2(c, d);
}

}  // namespace

double alpha_quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return alpha_from_edges(b - a, c - a);
}

double metric_alpha_quality(const Eigen::Matrix3d& inverse_length_form, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return alpha_from_edges(inverse_length_form * (b - a), inverse_length_form * (c - a));
}

double metric_alpha_quality(const Metric& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  return metric_alpha_quality(m.inverse_length_form(), a, b, c);
}

std::array<double, 3> triangle_angles(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c) {
  return {angle_between(b - a, c - a), angle_between(c - b, a - b), angle_between(a - c, b - c)};
}

}  // namespace acsmesh
