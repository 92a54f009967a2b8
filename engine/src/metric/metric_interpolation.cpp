#include "acsmesh/metric_interpolation.hpp"

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace acsmesh {

namespace {

void check_weights(std::span<const Metric> metrics, std::span<const double> weights) {
  if (metrics.empty()) throw std::invalid_argument("metric interpolation: no metrics");
  if (metrics.size() != weights.size()) {
    throw std::invalid_argument("metric interpolation: " + std::to_string(metrics.size()) +
                                " metrics but " + std::to_string(weights.size()) + " weights");
  }
  double sum = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) {
      throw std::invalid_argument("metric interpolation: weight " + std::to_string(w) +
                                  " is negative or not finite");
    }
    sum += w;
  }
  if (std::abs(sum - 1.0) > 1e-9) {
    throw std::invalid_argument("metric interpolation: weights sum to " + std::to_string(sum) +
                                ", not 1");
  }
}

Eigen::Matrix3d log_of_length_form(const Metric& m) {
  const MetricFrame f = m.frame();
  const Eigen::Vector3d logh = f.sizes.array().log();
  return f.directions * logh.asDiagonal() * f.directions.transpose();
}

}  // namespace

Metric interpolate_linear(std::span<const Metric> metrics, std::span<const double> weights) {
  check_weights(metrics, weights);
  Eigen::Matrix3d t = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < metrics.size(); ++i) t += weights[i] * metrics[i].length_form();
  return Metric::from_length_form(t);
}

Metric interpolate_log_euclidean(std::span<const Metric> metrics, std::span<const double> weights) {
  check_weights(metrics, weights);
  Eigen::Matrix3d l = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < metrics.size(); ++i) l += weights[i] * log_of_length_form(metrics[i]);
  // log T is symmetric with eigenvalues ln h of modest magnitude: well conditioned at any
  // anisotropy, so the exponential is accurate in relative terms for every size.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (l + l.transpose()));
  const Eigen::Vector3d h = es.eigenvalues().array().exp();
  return Metric::from_sizes(h, es.eigenvectors());
}

Metric interpolate_linear(const Metric& a, const Metric& b, double t) {
  const std::array<Metric, 2> m{a, b};
  const std::array<double, 2> w{1.0 - t, t};
  return interpolate_linear(m, w);
}

Metric interpolate_log_euclidean(const Metric& a, const Metric& b, double t) {
  const std::array<Metric, 2> m{a, b};
  const std::array<double, 2> w{1.0 - t, t};
  return interpolate_log_euclidean(m, w);
}

}  // namespace acsmesh
