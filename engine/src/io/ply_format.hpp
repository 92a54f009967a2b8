#pragma once
// PLY (Stanford polygon file format) reader and writer: ASCII and binary of both byte orders,
// any element order, unknown elements and properties skipped, polygons kept.

#include <string>
#include <string_view>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::io {

// Parses PLY bytes into a soup; throws InputError naming the line (ASCII) or byte offset.
PolygonSoup read_ply(std::string_view bytes, std::string_view source, const ReadLimits& limits);
// Serialises a soup as binary little-endian (double xyz) or ASCII PLY that reads back exactly.
std::string write_ply(const PolygonSoup& soup, bool binary);

}  // namespace acsmesh::io
