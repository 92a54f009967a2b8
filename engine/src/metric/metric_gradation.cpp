#include "acsmesh/metric_gradation.hpp"

#include "acsmesh/metric_intersection.hpp"
#include "acsmesh/metric_length.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace acsmesh {

namespace {

// max_u |ln(h_a(u)/h_b(u))|: the ratio's extremes are the singular values of T_a·T_b⁻¹,
// computed as diag(h_a)·(R_aᵀR_b)·diag(1/h_b) (accurate for graded factors, see intersection).
double max_log_size_ratio(const Metric& a, const Metric& b) {
  if (a == b) return 0.0;
  const MetricFrame fa = a.frame();
  const MetricFrame fb = b.frame();
  const Eigen::Matrix3d c = fa.directions.transpose() * fb.directions;
  const Eigen::Matrix3d m = fa.sizes.asDiagonal() * c * fb.sizes.cwiseInverse().asDiagonal();
  const Eigen::Vector3d sigma = Eigen::JacobiSVD<Eigen::Matrix3d>(m).singularValues();
  return std::max(std::abs(std::log(sigma(0))), std::abs(std::log(sigma(2))));
}

}  // namespace

double log_gradation(const Eigen::Vector3d& xa, const Metric& a, const Eigen::Vector3d& xb,
                     const Metric& b) {
  const double r = max_log_size_ratio(a, b);
  if (r == 0.0) return 0.0;
  const double l = edge_length_linear(a, b, xb - xa);
  if (!(l > 0.0)) return std::numeric_limits<double>::infinity();
  return r / l;
}

double gradation(const Eigen::Vector3d& xa, const Metric& a, const Eigen::Vector3d& xb,
                 const Metric& b) {
  return std::exp(log_gradation(xa, a, xb, b));
}

Metric grown_metric(const Metric& a, const Eigen::Vector3d& e, double beta) {
  if (!(beta > 1.0) || !std::isfinite(beta)) {
    throw std::invalid_argument("grown_metric: beta must be finite and > 1");
  }
  const double eta = 1.0 + metric_length(a, e) * std::log(beta);
  return Metric::from_length_form(eta * a.length_form());
}

Metric bound_by_gradation(const Eigen::Vector3d& xa, const Metric& a, const Eigen::Vector3d& xb,
                          const Metric& b, double beta) {
  return intersect(b, grown_metric(a, xb - xa, beta));
}

}  // namespace acsmesh
