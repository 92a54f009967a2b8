#pragma once
// Wavefront OBJ: vertices and polygonal faces (texture coordinates, normals, groups and
// materials are ignored). Internal to the engine; the public entry points are in mesh_io.hpp.

#include <string>
#include <string_view>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::io {

// Parses OBJ text into a soup (polygons kept); throws InputError naming the line on bad input.
PolygonSoup read_obj(std::string_view bytes, std::string_view source, const ReadLimits& limits);
// Writes `v` and 1-based `f` lines; coordinates are printed so that they read back bit for bit.
std::string write_obj(const PolygonSoup& soup);

}  // namespace acsmesh::io
