// Newell normals: exact for planar polygons and the least-squares plane normal for non-planar
// ones, which a fan of triangle normals is not. Computed on the flat arrays (sequential access)
// rather than by circulating the halfedge mesh.

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {

void compute_face_normals(const FlatMesh& flat, PolyMesh& mesh) {
  const std::size_t nf = flat.num_faces();
  for (std::size_t f = 0; f < nf; ++f) {
    const std::span<const std::uint32_t> ids(flat.corners.data() + flat.face_start[f],
                                             flat.face_start[f + 1] - flat.face_start[f]);
    Eigen::Vector3d n = newell(flat.points, ids);
    const double len = n.norm();
    if (len > 0.0) n /= len;
    mesh.set_normal(OpenMesh::FaceHandle(static_cast<int>(f)),
                    OpenMesh::Vec3d(n.x(), n.y(), n.z()));
  }
}

}  // namespace acsmesh::prep
