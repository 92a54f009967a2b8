#pragma once
// Weighted blends of metrics: linear on the length form T (the paper's trilinear octree
// interpolation) and log-Euclidean, exp(Σ wᵢ·log Mᵢ) (docs/metric.md, "interpolation").

#include "acsmesh/metric.hpp"

#include <span>

namespace acsmesh {

// Σ wᵢ·Tᵢ. Weights must be as many as metrics, >= 0 and sum to 1 within 1e-9 (convexity keeps
// the result SPD); otherwise std::invalid_argument (a programming error, not user data).
Metric interpolate_linear(std::span<const Metric> metrics, std::span<const double> weights);

// exp(Σ wᵢ·log Mᵢ), evaluated as exp(Σ wᵢ·log Tᵢ) since log M = −2·log T. Same weight rules.
// Sizes blend geometrically; determinants blend log-linearly; no "swelling".
Metric interpolate_log_euclidean(std::span<const Metric> metrics, std::span<const double> weights);

// (1 − t)·Ta + t·Tb for t in [0, 1].
Metric interpolate_linear(const Metric& a, const Metric& b, double t);
// Log-Euclidean blend of a (t = 0) and b (t = 1).
Metric interpolate_log_euclidean(const Metric& a, const Metric& b, double t);

}  // namespace acsmesh
