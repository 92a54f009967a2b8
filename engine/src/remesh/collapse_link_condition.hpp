#pragma once
// Whether collapsing a halfedge of a triangle mesh keeps it a 2-manifold: the link condition
// with OpenMesh's boundary rules, the same answer as TriConnectivity::is_collapse_ok (tests
// compare the two on every halfedge of real meshes). OpenMesh's version tags the vertices of
// both rings in the mesh's status bits, so it cannot run from several threads; this one only
// reads, which lets collapse verdicts be judged in parallel.

#include "acsmesh/mesh_types.hpp"

namespace acsmesh::remesh_ops {

bool collapse_keeps_manifold(const TriMesh& m, OpenMesh::HalfedgeHandle v0v1);

}  // namespace acsmesh::remesh_ops
