#pragma once
// Internal state of ReferenceGeometry shared by its surface and curve halves.

#include <algorithm>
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

// One per group of input polygons (247 k on bunny_loop2), so kept small: 88 bytes, 152 with
// the fit's doubles (16 MB more on bunny_loop2, alive through the remesh's memory peak).
struct Patch {
  QuadricGraph<float> surface;  // meaningful when fitted
  float tolerance = 0.0f;       // model units: max distance of the quadric from the input
  bool fitted = false;
};
static_assert(sizeof(Patch) <= 88);

struct Curve {
  std::vector<std::uint32_t> vertices;  // input vertex indices along the chain
  // The input triangles on the two sides of each segment: first the one whose winding runs
  // along the chain, then the one across (kNoTriangle where a boundary has no face).
  std::vector<std::array<std::uint32_t, 2>> segment_triangles;
  bool closed = false;
};

// The curve of each index that has one (kNoCurve for the others), from a dense array: a
// per-edge array was 6.7 MB on bunny_loop2, alive through the remesh, for its 245 sharp edges.
class SparseCurveIndex {
 public:
  SparseCurveIndex() = default;
  explicit SparseCurveIndex(const std::vector<std::uint32_t>& dense) {
    for (std::uint32_t i = 0; i < dense.size(); ++i) {
      if (dense[i] != kNoCurve) entries_.push_back({i, dense[i]});
    }
  }
  std::uint32_t operator[](std::size_t i) const {
    const auto it = std::lower_bound(entries_.begin(), entries_.end(), i,
                                     [](const Entry& e, std::size_t k) { return e.index < k; });
    return it != entries_.end() && it->index == i ? it->curve : kNoCurve;
  }

 private:
  struct Entry {
    std::uint32_t index, curve;
  };
  std::vector<Entry> entries_;  // ascending index
};

}  // namespace remesh_ops

struct ReferencePatches::Data {
  ReferenceOptions options;
  double diagonal = 0.0;
  double max_deviation = 0.0;                // options.max_deviation_relative · D
  std::vector<std::uint32_t> polygon_patch;  // patch of each prepared polygon
  std::vector<remesh_ops::Patch> patches;
  double seconds = 0.0;
};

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
  remesh_ops::SparseCurveIndex edge_curves;    // by triangulated edge
  remesh_ops::SparseCurveIndex vertex_curves;  // by triangulated vertex (non-corner feature)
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
