#include "acsmesh/metric_length.hpp"
#include "acsmesh/quality_report.hpp"

namespace acsmesh {

std::vector<double> metric_edge_lengths(const TriMesh& mesh, const ControlSpace& control_space) {
  // One metric query per vertex (batched), shared by all its edges.
  std::vector<Eigen::Vector3d> points(mesh.n_vertices());
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i] = to_eigen(mesh.point(OpenMesh::VertexHandle(static_cast<int>(i))));
  }
  std::vector<Metric> metrics(points.size());
  control_space.metric_at(points, metrics);
  std::vector<double> lengths;
  lengths.reserve(mesh.n_edges());
  for (auto e : mesh.edges()) {
    const int a = mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx();
    const int b = mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)).idx();
    lengths.push_back(edge_length_linear(metrics[a], metrics[b], points[b] - points[a]));
  }
  return lengths;
}

}  // namespace acsmesh
