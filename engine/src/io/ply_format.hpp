#pragma once
// PLY (ASCII and binary little/big endian). Internal to the engine; see mesh_io.hpp.

#include <string>
#include <string_view>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::io {

// Parses PLY bytes into a soup (polygons kept); throws InputError on bad input.
PolygonSoup read_ply(std::string_view bytes, std::string_view source, const ReadLimits& limits);
// Writes a soup as binary little-endian or ASCII PLY.
std::string write_ply(const PolygonSoup& soup, bool binary);

}  // namespace acsmesh::io
