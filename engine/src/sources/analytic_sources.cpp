#include "acsmesh/analytic_sources.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace acsmesh {

PrincipalCurvatures analytic_curvatures(const ParametricSurface& surface,
                                        const Eigen::Vector3d& p) {
  const SurfaceParameter q = surface.closest_parameter(p);
  return surface.curvatures(q.u, q.v);
}

std::vector<MetricSource> analytic_sources(const ParametricSurface& surface,
                                           std::span<const Eigen::Vector3d> positions,
                                           const CurvatureSizing& sizing) {
  validate(sizing);
  std::vector<MetricSource> out(positions.size());
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, positions.size(), 256), [&](const auto& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          const SurfaceParameter q = surface.closest_parameter(positions[i]);
          const PrincipalCurvatures c = surface.curvatures(q.u, q.v);
          out[i].position = surface.point(q.u, q.v);
          out[i].metric = metric_from_curvature(c.k1, c.k2, c.d1, c.d2, c.normal, sizing);
          out[i].origin = SourceOrigin::kAnalytic;
        }
      });
  return out;
}

}  // namespace acsmesh
