#include <algorithm>
#include <cmath>
#include <numbers>

#include "acsmesh/quality_report.hpp"
#include "acsmesh/triangle_quality.hpp"

namespace acsmesh {

AngleStatistics angle_statistics(const TriMesh& mesh) {
  AngleStatistics s;
  const double limit = std::numbers::pi / 6;
  double min_angle = std::numbers::pi;
  std::size_t below = 0, total = 0;
  for (auto f : mesh.faces()) {
    Eigen::Vector3d p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      if (k < 3) p[k] = to_eigen(mesh.point(v));
      ++k;
    }
    for (double a : triangle_angles(p[0], p[1], p[2])) {
      min_angle = std::min(min_angle, a);
      below += a < limit;
      ++total;
    }
  }
  if (total == 0) return s;
  s.min_degrees = min_angle * 180.0 / std::numbers::pi;
  s.share_below_30 = static_cast<double>(below) / static_cast<double>(total);
  return s;
}

}  // namespace acsmesh
