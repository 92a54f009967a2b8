#pragma once
// Room for the elements a remesh adds. OpenMesh keeps each per-element array in a std::vector
// that doubles when full, and a start mesh's arrays are exactly full: the first vertex a split
// added to bunny_loop2's 1.1 M-face start mesh reallocated every array of the mesh at once,
// 0.45 s of copying into fresh pages and, with the old and the new buffer of its per-vertex
// data side by side, the pipeline's memory peak (558 -> 628 MB). Room reserved ahead is only
// address space until a split writes into it.

#include <cstddef>

#include "acsmesh/mesh_types.hpp"
#include "mesh/free_heap_pages.hpp"

namespace acsmesh {

// Capacity for n elements and the additions of a typical first remeshing sweep.
inline std::size_t with_growth_room(std::size_t n) {
  return n + n / 8 + 64;
}

// Reserves room in the mesh's own arrays for nv vertices, ne edges and nf faces; before an
// assign(), the copy then lands in the reserved buffers.
inline void reserve_growth_room(TriMesh& m, std::size_t nv, std::size_t ne, std::size_t nf) {
  m.reserve(with_growth_room(nv), with_growth_room(ne), with_growth_room(nf));
}

// For a property just added (its values are still the defaults): releases its buffer, then
// reserves one with room, so that the two never coexist (the released pages go back to the
// system: glibc kept them resident beside the new buffer, 14 MB on bunny_loop2's start mesh).
template <class Handle>
void give_new_property_room(TriMesh& m, Handle h) {
  auto& data = m.property(h).data_vector();
  const std::size_t n = data.size();
  data.clear();
  data.shrink_to_fit();
  release_free_heap_pages();
  data.reserve(with_growth_room(n));
  data.resize(n);
}

}  // namespace acsmesh
