#include "acsmesh/face_neighbourhood.hpp"

#include <algorithm>

namespace acsmesh {

Eigen::Vector3d face_centroid(const PolyMesh& mesh, OpenMesh::FaceHandle face) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto v : mesh.fv_range(face)) {
    c += to_eigen(mesh.point(v));
    ++n;
  }
  return n > 0 ? Eigen::Vector3d(c / n) : c;
}

NeighbourhoodGatherer::NeighbourhoodGatherer(const PreparedMesh& prepared)
    : prepared_(prepared),
      face_mark_(prepared.mesh.n_faces(), 0),
      vertex_mark_(prepared.mesh.n_vertices(), 0) {}

void NeighbourhoodGatherer::gather(OpenMesh::FaceHandle face, const NeighbourhoodOptions& options,
                                   FaceNeighbourhood& out) {
  if (++stamp_ == 0) {  // wrapped: clear the marks once every 2^32 gathers
    std::fill(face_mark_.begin(), face_mark_.end(), 0);
    std::fill(vertex_mark_.begin(), vertex_mark_.end(), 0);
    stamp_ = 1;
  }
  out.points.clear();
  out.faces.clear();
  out.ring_start.assign(1, 0);
  out.centre = face_centroid(prepared_.mesh, face);
  out.layers_used = 0;

  take_face(face, options, out);
  out.ring_start.push_back(static_cast<int>(out.faces.size()));
  grow(std::max(0, options.layers), options, out);
}

void NeighbourhoodGatherer::extend(int layers, const NeighbourhoodOptions& options,
                                   FaceNeighbourhood& out) {
  if (layers <= out.layers_used || out.faces.empty()) return;
  grow(layers, options, out);
}

void NeighbourhoodGatherer::take_face(OpenMesh::FaceHandle f, const NeighbourhoodOptions& options,
                                      FaceNeighbourhood& out) {
  const PolyMesh& mesh = prepared_.mesh;
  face_mark_[f.idx()] = stamp_;
  out.faces.push_back(f.idx());
  for (auto v : mesh.fv_range(f)) {
    if (vertex_mark_[v.idx()] != stamp_) {
      vertex_mark_[v.idx()] = stamp_;
      out.points.push_back(to_eigen(mesh.point(v)));
    }
  }
  if (options.add_face_centroids) out.points.push_back(face_centroid(mesh, f));
}

void NeighbourhoodGatherer::grow(int target_layers, const NeighbourhoodOptions& options,
                                 FaceNeighbourhood& out) {
  const PolyMesh& mesh = prepared_.mesh;
  // The outermost ring gathered so far is where the next one starts.
  std::size_t ring_begin = static_cast<std::size_t>(out.ring_start[out.ring_start.size() - 2]);
  for (int layer = out.layers_used + 1; layer <= options.max_layers; ++layer) {
    const bool need_more = static_cast<int>(out.points.size()) < options.min_points;
    if (layer > target_layers && !need_more) break;
    std::size_t ring_end = out.faces.size();
    for (std::size_t k = ring_begin; k < ring_end; ++k) {
      OpenMesh::FaceHandle f(out.faces[k]);
      for (auto h : mesh.fh_range(f)) {
        if (prepared_.is_feature_edge(mesh.edge_handle(h))) continue;
        OpenMesh::FaceHandle g = mesh.opposite_face_handle(h);
        if (g.is_valid() && face_mark_[g.idx()] != stamp_) take_face(g, options, out);
      }
    }
    if (out.faces.size() == ring_end) break;  // nothing new is reachable
    out.ring_start.push_back(static_cast<int>(out.faces.size()));
    ring_begin = ring_end;
    out.layers_used = layer;
  }

  double sum = 0.0;
  for (const auto& p : out.points) sum += (p - out.centre).norm();
  out.average_radius = out.points.empty() ? 0.0 : sum / static_cast<double>(out.points.size());
}

}  // namespace acsmesh
