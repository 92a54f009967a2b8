#pragma once
// Encoder entry point with an explicit Draco connectivity method, for measurements and tests
// of the method choice; encode_draco() uses kDefaultDracoMethod.

#include <string>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_soup.hpp"
#include "io/draco_header_guard.hpp"

namespace acsmesh::io {

// Edgebreaker: 2-5.5x smaller than sequential on every tests/data mesh (docs/draco.md).
inline constexpr DracoMethod kDefaultDracoMethod = DracoMethod::kEdgebreaker;

// encode_draco() with the given connectivity method.
std::string encode_draco_with_method(const PolygonSoup& soup, const WriteOptions& options,
                                     DracoMethod method);

}  // namespace acsmesh::io
