#include "acsmesh/metric_from_curvature.hpp"

#include "acsmesh/input_error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace acsmesh {

namespace {

constexpr const char* kSource = "curvature sizing";

[[noreturn]] void bad_parameter(const char* name, double value, const char* rule) {
  std::ostringstream s;
  s << name << " = " << value << ": " << rule;
  throw InputError(InputError::Kind::kInvalidParameter, kSource, name, s.str());
}

// Requested size along one principal direction before anisotropy capping.
double principal_size(double kappa, const CurvatureSizing& p) {
  double h = p.h_max;
  if (kappa > 0.0) {
    h = std::min(h, p.gamma_c / kappa);
    // Sagitta of a chord h on a circle of radius 1/κ is ≈ κh²/8.
    if (p.chord_tolerance > 0.0) h = std::min(h, std::sqrt(8.0 * p.chord_tolerance / kappa));
  }
  return std::max(h, p.h_min);  // h_min last: it keeps the tensor non-singular (paper eq. 2)
}

}  // namespace

void validate(const CurvatureSizing& p) {
  if (!std::isfinite(p.h_min) || !(p.h_min > 0.0)) {
    bad_parameter("h_min", p.h_min, "must be positive and finite");
  }
  if (!std::isfinite(p.h_max) || !(p.h_max > 0.0)) {
    bad_parameter("h_max", p.h_max, "must be positive and finite");
  }
  if (p.h_min > p.h_max) {
    std::ostringstream s;
    s << "h_min = " << p.h_min << " exceeds h_max = " << p.h_max;
    throw InputError(InputError::Kind::kInvalidParameter, kSource, "h_min", s.str());
  }
  if (!std::isfinite(p.gamma_c) || !(p.gamma_c > 0.0)) {
    bad_parameter("gamma_c", p.gamma_c, "must be positive and finite");
  }
  if (!std::isfinite(p.gamma_a) || !(p.gamma_a >= 1.0)) {
    bad_parameter("gamma_a", p.gamma_a, "must be finite and >= 1 (it bounds h_max/h_min)");
  }
  if (!std::isfinite(p.chord_tolerance) || !(p.chord_tolerance >= 0.0)) {
    bad_parameter("chord_tolerance", p.chord_tolerance, "must be finite and >= 0 (0 = off)");
  }
}

Eigen::Vector3d curvature_sizes(double k1, double k2, const CurvatureSizing& p) {
  validate(p);
  if (!std::isfinite(k1) || !std::isfinite(k2)) {
    std::ostringstream s;
    s << "principal curvatures (" << k1 << ", " << k2 << ") are not finite";
    throw InputError(InputError::Kind::kNonFinite, kSource, "curvature", s.str());
  }
  double h1 = principal_size(std::abs(k1), p);
  double h2 = principal_size(std::abs(k2), p);
  const double lo = std::min(h1, h2);
  const double cap = p.gamma_a * lo;  // eq. (4): the larger size is cut back, never h_min raised
  h1 = std::min(h1, cap);
  h2 = std::min(h2, cap);
  return {h1, h2, cap};  // eq. (3): h3 = γa·min(h1, h2)
}

Metric metric_from_curvature(double k1, double k2, const Eigen::Vector3d& e1,
                             const Eigen::Vector3d& e2, const Eigen::Vector3d& e3,
                             const CurvatureSizing& p) {
  const Eigen::Vector3d h = curvature_sizes(k1, k2, p);
  const auto degenerate = [&] {
    throw InputError(InputError::Kind::kDegenerate, kSource, "directions",
                     "principal directions and normal do not span 3-D (zero, parallel or "
                     "non-finite vectors)");
  };
  if (!e1.allFinite() || !e2.allFinite() || !e3.allFinite()) degenerate();
  const double n3 = e3.norm();
  if (!(n3 > 0.0)) degenerate();
  const Eigen::Vector3d n = e3 / n3;
  // e1 projected into the tangent plane; if it is (nearly) along n, derive it from e2.
  Eigen::Vector3d t1 = e1 - e1.dot(n) * n;
  if (!(t1.norm() > 1e-8 * e1.norm())) {
    const Eigen::Vector3d t2 = e2 - e2.dot(n) * n;
    if (!(t2.norm() > 1e-8 * e2.norm())) degenerate();
    t1 = t2.cross(n);
  }
  t1.normalize();
  Eigen::Matrix3d r;
  r.col(0) = t1;
  r.col(1) = n.cross(t1);
  r.col(2) = n;
  return Metric::from_sizes(h, r);
}

}  // namespace acsmesh
