#pragma once
// The halfedge mesh types of the engine, on OpenMesh with double precision.
// PolyMesh holds prepared polygonal input (polygons kept); TriMesh is what remeshing edits.
// Include this only where halfedge connectivity is needed: OpenMesh headers are heavy.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace acsmesh {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
};

using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

// An OpenMesh point or normal as an Eigen vector (the engine's geometry type).
inline Eigen::Vector3d to_eigen(const OpenMesh::Vec3d& p) {
  return {p[0], p[1], p[2]};
}

// Bounding box of a mesh's vertices.
template <typename Mesh>
Eigen::AlignedBox3d bounding_box(const Mesh& mesh) {
  Eigen::AlignedBox3d box;
  for (auto v : mesh.vertices()) box.extend(to_eigen(mesh.point(v)));
  return box;
}

}  // namespace acsmesh
