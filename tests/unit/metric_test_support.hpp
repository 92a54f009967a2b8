#pragma once
// Random metrics for the metric property tests: fixed seeds, random rotations, sizes spanning
// 1e-4..1e4 and anisotropy up to 1e8.

#include "acsmesh/metric.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace acsmesh::testing {

class MetricSampler {
 public:
  explicit MetricSampler(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  // Log-uniform in [lo, hi].
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  Eigen::Vector3d unit_vector() {
    std::normal_distribution<> n;
    Eigen::Vector3d v(n(rng_), n(rng_), n(rng_));
    return v.normalized();
  }
  Eigen::Matrix3d rotation() {
    std::normal_distribution<> n;
    Eigen::Quaterniond q(n(rng_), n(rng_), n(rng_), n(rng_));
    return q.normalized().toRotationMatrix();
  }
  // Sizes in [1e-4, 1e4] with max/min <= max_ratio (sorted ascending).
  Eigen::Vector3d sizes(double max_ratio) {
    const double ratio = log_uniform(1.0, max_ratio);
    const double lo = log_uniform(1e-4, 1e4 / ratio);
    Eigen::Vector3d h(lo, lo * log_uniform(1.0, ratio), lo * ratio);
    std::sort(h.data(), h.data() + 3);
    return h;
  }
  Metric metric(double max_ratio) { return Metric::from_sizes(sizes(max_ratio), rotation()); }
  // Mix of everything: isotropic, mild, strong and extreme (1e8) anisotropy, exact
  // degeneracies (two equal sizes), sizes at the ends of the range.
  Metric any_metric() {
    switch (std::uniform_int_distribution<>(0, 5)(rng_)) {
      case 0:
        return Metric::isotropic(log_uniform(1e-4, 1e4));
      case 1:
        return metric(10.0);
      case 2:
        return metric(1e4);
      case 3:
        return Metric::from_sizes(1e-4, 1.0, 1e4, rotation());
      case 4: {
        const double h = log_uniform(1e-4, 1e-2);
        return Metric::from_sizes(h, h, h * 1e6, rotation());
      }
      default:
        return metric(1e8);
    }
  }

 private:
  std::mt19937_64 rng_;
};

// Condition number of the length form (largest over the given metrics' size spread).
inline double spread(const Metric& a) {
  const Eigen::Vector3d h = a.sizes();
  return h(2) / h(0);
}
inline double spread(const Metric& a, const Metric& b) {
  const Eigen::Vector3d ha = a.sizes();
  const Eigen::Vector3d hb = b.sizes();
  return std::max(ha(2), hb(2)) / std::min(ha(0), hb(0));
}

// Relative tolerance of quantities determined by a T with condition number kappa: the stored
// entries fix the small sizes only to eps·h_max, so nothing better than eps·kappa is possible.
inline double tol_for(double kappa) {
  return std::max(1e-12, 64.0 * std::numeric_limits<double>::epsilon() * kappa);
}

inline double rel_diff(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

}  // namespace acsmesh::testing
