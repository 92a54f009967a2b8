// Corners (paper §7): a feature vertex (on a boundary or sharp edge) is a corner when it has
// ≠ 2 feature edges (chain ends, junctions) or when its two feature edges turn by more than
// corner_angle_degrees, i.e. the angle between them is below 180° − corner_angle.

#include <cmath>
#include <numbers>

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {

void mark_corners(const PolyMesh& mesh, const std::vector<std::uint8_t>& edge_flags,
                  double corner_angle_degrees, std::vector<std::uint8_t>& vertex_flags) {
  // Edges a = u − v and b = w − v turn by more than α exactly when â·b̂ > cos(180° − α).
  const double limit = -std::cos(corner_angle_degrees * std::numbers::pi / 180.0);
  vertex_flags.assign(mesh.n_vertices(), 0);
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    const OpenMesh::VertexHandle v(static_cast<int>(i));
    int count = 0;
    OpenMesh::Vec3d dir[2];
    for (OpenMesh::HalfedgeHandle h : mesh.voh_range(v)) {
      if ((edge_flags[mesh.edge_handle(h).idx()] & (kEdgeBoundary | kEdgeSharp)) == 0) continue;
      if (count < 2) dir[count] = mesh.point(mesh.to_vertex_handle(h)) - mesh.point(v);
      ++count;
    }
    if (count == 0) continue;
    vertex_flags[i] = kVertexBoundary;
    bool corner = count != 2;
    if (!corner) {
      const double l0 = dir[0].norm(), l1 = dir[1].norm();
      corner = l0 == 0.0 || l1 == 0.0 || OpenMesh::dot(dir[0], dir[1]) / (l0 * l1) > limit;
    }
    if (corner) vertex_flags[i] |= kVertexCorner;
  }
}

}  // namespace acsmesh::prep
