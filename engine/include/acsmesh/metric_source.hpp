#pragma once
// MetricSource: a metric requested at a point (paper §4.2), the input of control-space
// construction. Sources come from face curvature, boundary-contour curvature, analytic
// surfaces (the "F" reference of paper §5) or the user (the intersection-update API).

#include <cstdint>

#include <Eigen/Core>

#include "acsmesh/metric.hpp"

namespace acsmesh {

enum class SourceOrigin : std::uint8_t {
  kFaceCurvature = 1,
  kContourCurvature = 2,
  kAnalytic = 3,
  kUser = 4,
};

const char* to_string(SourceOrigin origin);

struct MetricSource {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Metric metric;
  SourceOrigin origin = SourceOrigin::kUser;
};

}  // namespace acsmesh
