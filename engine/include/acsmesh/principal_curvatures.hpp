#pragma once
// Principal curvatures of a surface at a point, with the frame they define.

#include <Eigen/Core>

namespace acsmesh {

// Signed curvatures with respect to `normal`, |k1| >= |k2|; d1, d2, normal form a right-handed
// orthonormal frame (d1 the direction of k1).
struct PrincipalCurvatures {
  double k1 = 0.0, k2 = 0.0;
  Eigen::Vector3d d1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d d2 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

}  // namespace acsmesh
