#pragma once
// Object File Format (OFF, Geomview): ASCII headers OFF, COFF, NOFF, NCOFF, STOFF, ... with
// polygonal faces. Internal to the engine; the public entry points are in mesh_io.hpp.

#include <string>
#include <string_view>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::io {

// True when `word` is an OFF header keyword we read ("OFF", "COFF", "NOFF", "STCNOFF", ...).
bool is_off_header_word(std::string_view word);
// Parses ASCII OFF into a soup (polygons kept); throws InputError naming the line on bad input.
PolygonSoup read_off(std::string_view bytes, std::string_view source, const ReadLimits& limits);
// Writes "OFF", the counts, one vertex and one face per line; coordinates round-trip exactly.
std::string write_off(const PolygonSoup& soup);

}  // namespace acsmesh::io
