#pragma once
// Bounds on a metric's principal sizes: anisotropy cap and [h_min, h_max] clamp. Both keep the
// principal directions and only move sizes.

#include "acsmesh/metric.hpp"

namespace acsmesh {

// Caps h_max/h_min at gamma_a (>= 1) by cutting the larger sizes back to gamma_a·h_min, as the
// authors' code does: it only refines, so the capped metric still satisfies the original
// request in every direction. std::invalid_argument if gamma_a < 1 or not finite.
Metric clamp_anisotropy(const Metric& m, double gamma_a);

// Clamps every principal size to [h_min, h_max] (0 < h_min <= h_max, finite), as MMG does after
// intersection; std::invalid_argument otherwise.
Metric clamp_sizes(const Metric& m, double h_min, double h_max);
// The same for a metric whose frame is already known (f = m.frame()): no second
// eigendecomposition, the same bits.
Metric clamp_sizes(const Metric& m, const MetricFrame& f, double h_min, double h_max);
// Whether sizes of frame f lie within [h_min, h_max], so that clamp_sizes returns the metric as
// it is.
inline bool sizes_within(const MetricFrame& f, double h_min, double h_max) {
  return f.sizes(0) >= h_min && f.sizes(2) <= h_max;
}

}  // namespace acsmesh
