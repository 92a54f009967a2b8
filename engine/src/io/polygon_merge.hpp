#pragma once
// Rebuilds polygons from a triangulation whose added (non-original) edges are flagged per
// corner, as in Draco's preserve-polygons convention: a flag on corner c means the edge
// opposite c was added when the polygon was triangulated.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::io {

struct MergeStats {
  std::size_t polygons = 0;            // faces of degree > 3 produced by merging
  std::size_t fallback_triangles = 0;  // triangles kept because their flags were inconsistent
};

// Appends the merged faces to soup (whose points the triangle ids index). Groups whose flags
// are inconsistent (an added edge not shared by exactly two triangles, or a merged boundary
// that is not one simple loop) stay triangles. Throws InputError (kTooLarge) for a polygon
// above max_degree.
MergeStats merge_flagged_triangles(const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                   const std::vector<std::uint8_t>& added_corner,
                                   std::size_t max_degree, std::string_view source,
                                   PolygonSoup& soup);

}  // namespace acsmesh::io
