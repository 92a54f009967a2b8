#pragma once
// Polygon triangulation (paper §2 step 4): every polygon of the prepared mesh is split into
// triangles by ear clipping in its best-fit plane, best ear first, before remeshing edits it.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "acsmesh/mesh_types.hpp"
#include "acsmesh/prepared_mesh.hpp"

namespace acsmesh {

// Triangles (indices into loop) of one simple polygon, possibly non-convex and non-planar:
// ear clipping in the best-fit (Newell) plane, each step cutting the ear of best quality
// (largest α = 4√3·A/Σℓ² in 3D), never producing a degenerate or inverted triangle when any
// valid ear exists; falls back to the best available ear for self-overlapping input.
// Always n - 2 triangles for n >= 3 corners, in the loop's orientation.
std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(
    std::span<const Eigen::Vector3d> loop);

// As above; diagonal_allowed(i, j) (loop indices, i != j, not neighbours) says whether the cut
// i-j may be made. Ears whose diagonal is refused are used only when no other ear is left.
std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(
    std::span<const Eigen::Vector3d> loop,
    const std::function<bool(std::uint32_t, std::uint32_t)>& diagonal_allowed);

struct TriangulatedMesh {
  // Same vertex indices and points as prepared.mesh. Without face normals: nothing reads them
  // before the remesh computes its output's (27 MB on bunny_loop2's 1.1 M triangles).
  TriMesh mesh;
  std::vector<std::uint8_t> edge_flags;     // per TriMesh edge: EdgeFlag bits of the polygon
                                            // edge it came from; diagonals 0
  std::vector<std::uint8_t> vertex_flags;   // copy of prepared.vertex_flags
  std::vector<std::uint32_t> face_polygon;  // index of the source polygon per triangle
};

// Splits every polygon of a prepared mesh into triangles (triangles pass through unchanged).
// Polygon i keeps face index i (as its last triangle), edges keep their indices and new
// diagonals come after them; cut edges of the prepared mesh stay cut. A diagonal never joins
// two vertices already joined when any ear allows it, so a manifold input stays manifold.
TriangulatedMesh triangulate_polygons(const PreparedMesh& prepared);

}  // namespace acsmesh
