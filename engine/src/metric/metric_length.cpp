#include "acsmesh/metric_length.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <utility>

namespace acsmesh {

namespace {

// Logarithmic mean (x − y)/ln(x/y) of x, y > 0. Near x = y the quotient cancels badly, so use
// its series in u = (x − y)/(x + y): mean = m·(1 − u²/3 − 4u⁴/45 − ...), m = (x + y)/2.
double log_mean(double x, double y) {
  if (!(x > 0.0) || !(y > 0.0)) return 0.0;  // limit of the mean when one end is 0
  if (x < y) std::swap(x, y);                // exactly symmetric in its arguments
  const double m = 0.5 * (x + y);
  const double u = (x - y) / (x + y);
  const double u2 = u * u;
  if (u2 < 1e-4) return m * (1.0 - u2 / 3.0 - 4.0 * u2 * u2 / 45.0);
  return (x - y) / std::log1p((x - y) / y);
}

}  // namespace

double metric_length(const Metric& m, const Eigen::Vector3d& v) {
  // Cholesky solve is backward stable; no inverse is formed.
  return m.length_form().llt().solve(v).norm();
}

double directional_size(const Metric& m, const Eigen::Vector3d& u) {
  return u.norm() / metric_length(m, u);
}

double edge_length_midpoint(const Metric& a, const Metric& b, const Eigen::Vector3d& e) {
  const Eigen::Matrix3d mid = 0.5 * (a.length_form() + b.length_form());
  return mid.llt().solve(e).norm();
}

double linear_size_edge_length(double la, double lb) {
  // ∫₀¹ |e|/h(t) dt with h linear = 1/(log mean of 1/la and 1/lb) — the harmonic counterpart.
  if (!(la > 0.0) || !(lb > 0.0)) return 0.0;  // a zero vector has length 0 in any metric
  return 1.0 / log_mean(1.0 / la, 1.0 / lb);
}

double geometric_size_edge_length(double la, double lb) {
  return log_mean(la, lb);
}

double edge_length_linear(const Metric& a, const Metric& b, const Eigen::Vector3d& e) {
  return linear_size_edge_length(metric_length(a, e), metric_length(b, e));
}

double edge_length_geometric(const Metric& a, const Metric& b, const Eigen::Vector3d& e) {
  return geometric_size_edge_length(metric_length(a, e), metric_length(b, e));
}

}  // namespace acsmesh
