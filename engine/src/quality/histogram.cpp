#include <algorithm>
#include <cmath>

#include "acsmesh/quality_report.hpp"

namespace acsmesh {

std::vector<double> metric_length_histogram_edges() {
  // 1/√2 and √2 are bounds so that the "in range" share can be read off the buckets.
  return {0.0, 0.25, 0.5, std::sqrt(0.5), 0.8, 0.9, 1.0, 1.1, 1.25, std::sqrt(2.0), 2.0, 4.0};
}

std::vector<double> alpha_histogram_edges() {
  return {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
}

Histogram make_histogram(std::vector<double> edges, const std::vector<double>& values) {
  Histogram h;
  h.counts.assign(edges.size(), 0);
  h.edges = std::move(edges);
  if (h.edges.empty()) return h;
  for (double v : values) {
    // Index of the last bound <= v; values below the first bound (and NaN) go to bucket 0.
    const auto it = std::upper_bound(h.edges.begin(), h.edges.end(), v);
    const std::size_t i = it == h.edges.begin() ? 0 : std::size_t(it - h.edges.begin()) - 1;
    ++h.counts[i];
  }
  return h;
}

}  // namespace acsmesh
