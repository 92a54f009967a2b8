#include "acsmesh/metric_source.hpp"

namespace acsmesh {

const char* to_string(SourceOrigin origin) {
  switch (origin) {
    case SourceOrigin::kFaceCurvature: return "face_curvature";
    case SourceOrigin::kContourCurvature: return "contour_curvature";
    case SourceOrigin::kAnalytic: return "analytic";
    case SourceOrigin::kUser: return "user";
  }
  return "unknown";
}

}  // namespace acsmesh
