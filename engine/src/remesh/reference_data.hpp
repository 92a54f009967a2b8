#pragma once
// Internal state of ReferenceGeometry shared by its surface and curve halves.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "acsmesh/quadric_fit.hpp"
#include "acsmesh/reference_geometry.hpp"

namespace acsmesh {

class TriangleBvh;

namespace remesh_ops {

// One per group of input polygons (0.49 M on bunny_loop2), so kept small: fit.ok() says
// whether it holds.
struct Patch {
  QuadricFit fit;
  double tolerance = 0.0;  // model units: max distance of the quadric from the input triangles
};

struct Curve {
  std::vector<std::uint32_t> vertices;  // input vertex indices along the chain
  // The input triangles on the two sides of each segment: first the one whose winding runs
  // along the chain, then the one across (kNoTriangle where a boundary has no face).
  std::vector<std::array<std::uint32_t, 2>> segment_triangles;
  bool closed = false;
};

}  // namespace remesh_ops

struct ReferenceGeometry::Data {
  ReferenceOptions options;
  double diagonal = 0.0;
  double max_deviation = 0.0;  // options.max_deviation_relative · D
  // Input triangles.
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> vertex_triangle_start, vertex_triangles;  // CSR vertex -> triangles
  std::vector<std::uint32_t> triangle_patch;                           // patch of each
  std::vector<remesh_ops::Patch> patches;
  std::unique_ptr<TriangleBvh> bvh;  // global closest-point search
  // Curves.
  std::vector<remesh_ops::Curve> curves;
  std::vector<std::uint32_t> edge_curve;    // per triangulated edge
  std::vector<std::uint32_t> vertex_curve;  // per triangulated vertex (non-corner feature)
  ReferenceStats stats;

  Eigen::Vector3d triangle_normal(std::uint32_t t) const {
    const auto& c = triangles[t];
    return unit_triangle_normal(points[c[0]], points[c[1]], points[c[2]]);
  }

  Data();
  ~Data();
  void build_curves(const TriMesh& mesh, const std::vector<std::uint8_t>& edge_flags,
                    const std::vector<std::uint8_t>& vertex_flags);
};

}  // namespace acsmesh
