#pragma once
// Generator of the paper's cube inputs (§7, Figs. 6-7): a unit cube whose faces are irregular
// polygons (quads of an n×n grid per side, some merged into hexagons, interior points jittered
// in their side's plane), so that remeshing must recover 6 planar sides, 12 sharp edges and 8
// corners from a coarse or a fine polygonal tessellation. Deterministic per seed.

#include <cstddef>
#include <cstdint>

#include "acsmesh/polygon_soup.hpp"

namespace acsmesh {

struct CubeMeshOptions {
  std::uint64_t seed = 1;
  std::size_t cells = 21;    // grid cells per cube edge: 21 gives 2 648 points (paper: 2 592)
  double jitter = 0.25;      // in-plane jitter of interior points, as a fraction of a cell
  double merge_share = 0.6;  // share of quads merged in pairs into hexagons
  double side = 1.0;         // cube edge length; the cube is centred at the origin
};

// The cube as a polygon soup, outward oriented; InputError(kInvalidParameter) for bad options.
PolygonSoup generate_cube_mesh(const CubeMeshOptions& options = {});

}  // namespace acsmesh
