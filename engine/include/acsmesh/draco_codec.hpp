#pragma once
// Draco on the wire: polygon soups encoded as Draco triangle meshes that keep their polygons
// (the preserve-polygons "added_edges" corner attribute), and a guarded decoder for untrusted
// bytes: header, version, method and declared counts are checked against ReadLimits before
// libdraco allocates anything, and no std::bad_alloc escapes.

#include <string>
#include <string_view>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh {

// Checks the Draco header and declared counts without decoding; throws InputError on failure.
void check_draco_header(std::string_view bytes, std::string_view source, const ReadLimits& limits);

// Decodes Draco bytes into a soup: points welded through the position mapping, triangles merged
// back into polygons across edges flagged as added. Throws InputError on any bad input.
PolygonSoup decode_draco(std::string_view bytes, std::string_view source,
                         const ReadLimits& limits = {});

// Encodes a soup; polygons are fan-triangulated with the added edges flagged (when
// options.draco_preserve_polygons), positions lossless unless draco_position_bits > 0.
std::string encode_draco(const PolygonSoup& soup, const WriteOptions& options = {});

}  // namespace acsmesh
