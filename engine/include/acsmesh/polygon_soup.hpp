#pragma once
// PolygonSoup: faces as vertex-index lists over a point array, exactly as a file stores them.
// Readers produce it and writers consume it; it keeps polygons (no triangulation) and carries
// no connectivity, so it can hold any input, however broken, until preprocessing repairs it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace acsmesh {

struct PolygonSoup {
  std::vector<Eigen::Vector3d> points;
  // Face f uses corners[face_start[f] .. face_start[f+1]); face_start always begins with 0.
  std::vector<std::uint32_t> face_start{0};
  std::vector<std::uint32_t> corners;
  // Consecutive repeated indices inside a face ("f 1 2 2 3") that the reader dropped.
  std::size_t repeated_corners_dropped = 0;

  std::size_t num_points() const { return points.size(); }
  std::size_t num_faces() const { return face_start.size() - 1; }
  std::size_t degree(std::size_t f) const { return face_start[f + 1] - face_start[f]; }
  std::span<const std::uint32_t> face(std::size_t f) const {
    return {corners.data() + face_start[f], degree(f)};
  }
  void add_face(std::span<const std::uint32_t> vertex_ids) {
    corners.insert(corners.end(), vertex_ids.begin(), vertex_ids.end());
    face_start.push_back(static_cast<std::uint32_t>(corners.size()));
  }
  bool all_triangles() const { return corners.size() == 3 * num_faces(); }
};

}  // namespace acsmesh
