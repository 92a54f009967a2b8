#pragma once
// Removal of a mesh's deleted elements that keeps the survivors in their order.
//
// OpenMesh's garbage_collection() moves the last live element into the first hole, which
// scatters a mesh laid out along a space-filling curve, and it maps every old handle to its new
// one in arrays of 4 bytes a vertex, halfedge and face: on bunny_loop2's start mesh, 95 %
// deleted after the first collapses, 18 MB on top of the remesh's memory peak. Here an
// element's new index is its rank among the live ones, read from a bitmap with a count per 64
// elements (under 2 bits an element).

#include "acsmesh/mesh_types.hpp"

namespace acsmesh {

// Removes the vertices, edges and faces whose status says deleted; every other element keeps
// its properties and its order among the survivors. Handles held across the call are stale,
// as with garbage_collection(). Needs vertex, edge and face status.
void compact_stably(TriMesh& mesh);

}  // namespace acsmesh
