#pragma once
// The local point set of a face for surface approximation (paper §4.1.1): the vertices of the
// face and of the faces in the next topological layers, reached across edges but never across
// boundary or sharp edges, extended layer by layer until at least min_points are gathered.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "acsmesh/prepared_mesh.hpp"

namespace acsmesh {

struct NeighbourhoodOptions {
  // Rings of faces around the face (the face itself is ring 0). The paper uses 2; the authors'
  // code counts the face as layer 1 and uses "3", which is 2 rings here plus face centroids.
  int layers = 2;
  int min_points = 6;
  int max_layers = 8;  // the extension stops here; fewer points than min_points -> no fit
  bool add_face_centroids = false;
};

struct FaceNeighbourhood {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> faces;       // faces reached, ring by ring (the face itself first)
  std::vector<int> ring_start;  // faces[ring_start[k] ..) are ring k; ring_start.back() = end
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // centroid of the face's vertices
  int layers_used = 0;
  double average_radius = 0.0;  // mean distance of the points from the centre
};

// Reusable gatherer: keeps per-mesh scratch marks so each gather costs only what it touches.
// One instance per thread.
class NeighbourhoodGatherer {
 public:
  explicit NeighbourhoodGatherer(const PreparedMesh& prepared);
  void gather(OpenMesh::FaceHandle face, const NeighbourhoodOptions& options,
              FaceNeighbourhood& out);
  // Adds rings to the neighbourhood the last gather() filled, out to `layers` in all (within
  // options.max_layers); no other gather may have run since.
  void extend(int layers, const NeighbourhoodOptions& options, FaceNeighbourhood& out);

 private:
  void take_face(OpenMesh::FaceHandle f, const NeighbourhoodOptions& options,
                 FaceNeighbourhood& out);
  void grow(int target_layers, const NeighbourhoodOptions& options, FaceNeighbourhood& out);

  const PreparedMesh& prepared_;
  std::vector<std::uint32_t> face_mark_, vertex_mark_;
  std::uint32_t stamp_ = 0;
};

// Centroid of a face's vertices.
Eigen::Vector3d face_centroid(const PolyMesh& mesh, OpenMesh::FaceHandle face);

}  // namespace acsmesh
