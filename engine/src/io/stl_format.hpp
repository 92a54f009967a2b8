#pragma once
// STL (ASCII and binary). Internal to the engine; see mesh_io.hpp.

#include <string>
#include <string_view>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::io {

// Parses STL bytes into a triangle soup; throws InputError on bad input.
PolygonSoup read_stl(std::string_view bytes, std::string_view source, const ReadLimits& limits);
// Writes a soup as binary or ASCII STL.
std::string write_stl(const PolygonSoup& soup, bool binary);

}  // namespace acsmesh::io
