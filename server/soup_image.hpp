#pragma once
// Soup images: an exact little-endian binary image of a PolygonSoup (float64 points, uint32
// face starts and corners) for checkpoints, where the result must come back bit for bit and in
// its order (mesh formats round positions or reorder elements). Layout: docs/checkpoints.md.

#include <string>
#include <string_view>

#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::server {

// The image of soup.
std::string soup_image(const PolygonSoup& soup);
// Parses an image, checking sizes, face starts and corner indices before use;
// std::runtime_error naming the problem otherwise.
PolygonSoup parse_soup_image(std::string_view bytes);

}  // namespace acsmesh::server
