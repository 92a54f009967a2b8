#include "acsmesh/metric_gradation.hpp"

#include "acsmesh/metric_intersection.hpp"
#include "acsmesh/metric_length.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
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

double axis_gradation_factor(const Eigen::Matrix3d& t, const Eigen::Matrix3d& t_inv) {
  const Eigen::Vector3d c = t_inv.colwise().norm().transpose();
  // u and −u give the same value, so 4 of the 8 orthants suffice.
  double best = 0.0;
  for (int s = 0; s < 4; ++s) {
    const Eigen::Vector3d w(c(0), (s & 1) ? -c(1) : c(1), (s & 2) ? -c(2) : c(2));
    best = std::max(best, (t * w).squaredNorm());
  }
  return std::sqrt(best);
}

bool bound_length_form_by_gradation(const Eigen::Matrix3d& ta, const Eigen::Matrix3d& ta_inv,
                                    const Eigen::Matrix3d& tb, const Eigen::Vector3d& e,
                                    double log_beta, Eigen::Matrix3d& out, double& h_lo,
                                    double& h_hi) {
  const double eta = 1.0 + (ta_inv * e).norm() * log_beta;
  // b inside grown(a) = η·T_a  <=>  σmax(X) <= 1 with X = (η·T_a)⁻¹·T_b. ‖X‖_F bounds σmax and
  // costs nothing; the pivot test is only needed near the boundary.
  const Eigen::Matrix3d x = (ta_inv * tb) / eta;
  constexpr double kInside = (1.0 + 1e-10) * (1.0 + 1e-10);
  if (x.squaredNorm() <= kInside) return false;
  if (largest_singular_value_squared_below(x, kInside)) return false;

  // Simultaneous reduction in the frame of G = η·T_a: N = G·M_b·G = YᵀY with Y = T_b⁻¹·G,
  // N = Q·Λ·Qᵀ; then (G ∩ b)⁻¹ in tensor form is G·Q·min(1, Λ⁻¹)·Qᵀ·G = P and T = P^(1/2).
  const Eigen::Matrix3d g = eta * ta;
  const auto fallback = [&] {
    out = intersect(Metric::from_length_form(tb), Metric::from_length_form(g)).length_form();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rs;
    rs.computeDirect(out, Eigen::EigenvaluesOnly);
    h_lo = rs.eigenvalues()(0);
    h_hi = rs.eigenvalues()(2);
    return true;
  };
  const Eigen::Matrix3d y = tb.inverse() * g;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(y.transpose() * y, Eigen::ComputeEigenvectors);
  // N squares the size ratios between b and G; the closed-form eigenvectors lose accuracy as
  // eps·λmax/λmin, so only similar metrics (neighbours in a graded field) take this path.
  if (!(es.eigenvalues()(0) > 1e-6 * es.eigenvalues()(2)) || !es.eigenvalues().allFinite()) {
    return fallback();
  }
  Eigen::Vector3d shrink;
  for (int i = 0; i < 3; ++i) {
    const double l = es.eigenvalues()(i);
    shrink(i) = l > 1.0 ? std::sqrt(1.0 / l) : 1.0;
  }
  const Eigen::Matrix3d k = g * es.eigenvectors() * shrink.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ps;
  ps.computeDirect(k * k.transpose(), Eigen::ComputeEigenvectors);
  const Eigen::Vector3d mu = ps.eigenvalues();
  // P squares the condition number of the result: same limit.
  if (!(mu(0) > 1e-6 * mu(2)) || !std::isfinite(mu(2))) return fallback();
  const Eigen::Vector3d h = mu.cwiseSqrt();
  const Eigen::Matrix3d& v = ps.eigenvectors();
  out = v * h.asDiagonal() * v.transpose();
  out = 0.5 * (out + out.transpose()).eval();
  h_lo = h(0);
  h_hi = h(2);
  return true;
}

}  // namespace acsmesh
