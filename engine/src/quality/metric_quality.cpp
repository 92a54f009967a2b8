#include "acsmesh/quality_report.hpp"
#include "acsmesh/triangle_quality.hpp"

namespace acsmesh {

std::vector<double> face_alpha_qualities(const TriMesh& mesh, const ControlSpace* control_space) {
  std::vector<std::array<Eigen::Vector3d, 3>> corners;
  corners.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    std::array<Eigen::Vector3d, 3> c;
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      if (k < 3) c[k] = to_eigen(mesh.point(v));
      ++k;
    }
    corners.push_back(c);
  }
  std::vector<double> alpha(corners.size());
  if (!control_space) {
    for (std::size_t i = 0; i < corners.size(); ++i) {
      alpha[i] = alpha_quality(corners[i][0], corners[i][1], corners[i][2]);
    }
    return alpha;
  }
  // The metric at the centroid stands for the whole triangle (one query per face, batched).
  std::vector<Eigen::Vector3d> centroids(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    centroids[i] = (corners[i][0] + corners[i][1] + corners[i][2]) / 3.0;
  }
  std::vector<Metric> metrics(corners.size());
  control_space->metric_at(centroids, metrics);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    alpha[i] = metric_alpha_quality(metrics[i], corners[i][0], corners[i][1], corners[i][2]);
  }
  return alpha;
}

}  // namespace acsmesh
