#include "acsmesh/metric_clamp.hpp"

#include <cmath>
#include <stdexcept>

namespace acsmesh {

Metric clamp_anisotropy(const Metric& m, double gamma_a) {
  if (!(gamma_a >= 1.0) || !std::isfinite(gamma_a)) {
    throw std::invalid_argument("clamp_anisotropy: gamma_a must be finite and >= 1");
  }
  const MetricFrame f = m.frame();
  const double cap = gamma_a * f.sizes(0);
  if (f.sizes(2) <= cap) return m;  // untouched: no rounding from a rebuild
  return Metric::from_sizes(f.sizes.cwiseMin(cap), f.directions);
}

Metric clamp_sizes(const Metric& m, double h_min, double h_max) {
  return clamp_sizes(m, m.frame(), h_min, h_max);
}

Metric clamp_sizes(const Metric& m, const MetricFrame& f, double h_min, double h_max) {
  if (!(h_min > 0.0) || !(h_min <= h_max) || !std::isfinite(h_max)) {
    throw std::invalid_argument("clamp_sizes: need 0 < h_min <= h_max, finite");
  }
  if (sizes_within(f, h_min, h_max)) return m;
  return Metric::from_sizes(f.sizes.cwiseMax(h_min).cwiseMin(h_max), f.directions);
}

}  // namespace acsmesh
