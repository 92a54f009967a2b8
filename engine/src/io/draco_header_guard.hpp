#pragma once
// Pre-decode guard for Draco bytes: reads the header, the optional metadata block and the
// declared connectivity counts with our own bounds-checked parser, so that hostile counts are
// refused before libdraco sizes any buffer by them (google/draco#1169 and the unchecked
// metadata entry sizes of libdraco 1.5.5).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "acsmesh/mesh_io.hpp"

namespace acsmesh::io {

enum class DracoMethod : std::uint8_t { kSequential = 0, kEdgebreaker = 1 };

// What the guard learnt from the header; counts are as declared, not yet decoded.
struct DracoHeaderInfo {
  DracoMethod method = DracoMethod::kEdgebreaker;
  bool has_metadata = false;
  std::uint64_t declared_vertices = 0;  // edgebreaker: vertices + split symbols; sequential: points
  std::uint64_t declared_faces = 0;     // triangles
  std::size_t connectivity_offset = 0;  // byte offset where the connectivity header starts
};

// Validates the header and counts against limits; throws InputError with location "byte N".
DracoHeaderInfo inspect_draco_header(std::string_view bytes, std::string_view source,
                                     const ReadLimits& limits);

}  // namespace acsmesh::io
