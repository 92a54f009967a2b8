#pragma once
// Generator of the paper's cylinder input (§7, Fig. 8): a closed cylinder with flat caps,
// tessellated by polygons (quads on the side and in concentric cap rings, some side quads merged
// into hexagons, triangles around each cap centre). Two circular sharp edges; deterministic.

#include <cstddef>
#include <cstdint>

#include "acsmesh/polygon_soup.hpp"

namespace acsmesh {

struct CylinderMeshOptions {
  std::uint64_t seed = 1;
  std::size_t around = 96;  // points around the circumference
  std::size_t along = 48;   // cells along the axis
  std::size_t rings = 16;   // concentric rings per cap
  double radius = 0.5;
  double height = 2.0;       // along z, centred at the origin
  double merge_share = 0.3;  // share of side quads merged in pairs into hexagons
};

// The cylinder as a polygon soup, outward oriented; InputError(kInvalidParameter) for bad
// options.
PolygonSoup generate_cylinder_mesh(const CylinderMeshOptions& options = {});

}  // namespace acsmesh
