#pragma once
// Analytic metric sources ("F" in paper §5): the exact principal curvatures of a parametric
// surface at the closest point to each position, turned into metrics by eq. (2)–(4).

#include <span>
#include <vector>

#include "acsmesh/metric_from_curvature.hpp"
#include "acsmesh/metric_source.hpp"
#include "acsmesh/parametric_surface.hpp"

namespace acsmesh {

// Exact curvatures at the surface point closest to p.
PrincipalCurvatures analytic_curvatures(const ParametricSurface& surface, const Eigen::Vector3d& p);

// One source per position, placed at the closest surface point; parallel, deterministic.
std::vector<MetricSource> analytic_sources(const ParametricSurface& surface,
                                           std::span<const Eigen::Vector3d> positions,
                                           const CurvatureSizing& sizing);

}  // namespace acsmesh
