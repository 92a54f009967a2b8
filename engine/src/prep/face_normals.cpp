// Newell normals: exact for planar polygons and the least-squares plane normal for non-planar
// ones, which a fan of triangle normals is not.

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {

std::vector<Eigen::Vector3d> compute_face_normals(PolyMesh& mesh) {
  std::vector<Eigen::Vector3d> normals(mesh.n_faces());
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const OpenMesh::FaceHandle fh(static_cast<int>(f));
    const OpenMesh::HalfedgeHandle h0 = mesh.halfedge_handle(fh);
    const OpenMesh::Vec3d o = mesh.point(mesh.to_vertex_handle(h0));
    OpenMesh::Vec3d n(0, 0, 0);
    OpenMesh::HalfedgeHandle h = h0;
    do {
      const OpenMesh::HalfedgeHandle g = mesh.next_halfedge_handle(h);
      const OpenMesh::Vec3d a = mesh.point(mesh.to_vertex_handle(h)) - o;
      const OpenMesh::Vec3d b = mesh.point(mesh.to_vertex_handle(g)) - o;
      n[0] += (a[1] - b[1]) * (a[2] + b[2]);
      n[1] += (a[2] - b[2]) * (a[0] + b[0]);
      n[2] += (a[0] - b[0]) * (a[1] + b[1]);
      h = g;
    } while (h != h0);
    const double len = n.norm();
    if (len > 0.0) n /= len;
    mesh.set_normal(fh, n);
    normals[f] = Eigen::Vector3d(n[0], n[1], n[2]);
  }
  return normals;
}

}  // namespace acsmesh::prep
