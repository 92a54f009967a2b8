#pragma once
// STL reader and writer, binary and ASCII. STL stores independent triangles, so the reader
// welds bit-identical positions into shared vertices and the writer fan-triangulates polygons.

#include <string>
#include <string_view>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::io {

// Parses binary or ASCII STL bytes into a welded soup; throws InputError on bad data.
PolygonSoup read_stl(std::string_view bytes, std::string_view source, const ReadLimits& limits);
// Serialises a soup as binary (float32) or ASCII STL; polygons are fan-triangulated.
std::string write_stl(const PolygonSoup& soup, bool binary);

}  // namespace acsmesh::io
