#pragma once
// MeshRasterizer: renders a polygon mesh to an RGB image (orthographic view, flat shading,
// z-buffer, edges drawn over the faces, feature edges highlighted), so that the documentation's
// pictures come from the project's own tooling, reproducibly, without a display.

#include <cstdint>
#include <span>
#include <vector>

#include "acsmesh/mesh_types.hpp"

namespace acsmesh {

struct RasterImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes per pixel
};

struct RasterView {
  int width = 800;
  int height = 600;
  double azimuth_degrees = 35.0;    // rotation about +z of the viewer, 0 looks along +y
  double elevation_degrees = 25.0;  // viewer above the xy-plane
  bool draw_edges = true;
  double margin = 0.05;  // free border as a fraction of the image size
};

// Renders mesh (polygons filled as fans, so draw convex or star-shaped faces); edges whose entry in
// highlighted_edges (per edge index, may be empty) is non-zero are drawn in red. Throws
// InputError(kInvalidParameter) for a bad view size.
RasterImage rasterize_mesh(const PolyMesh& mesh, std::span<const std::uint8_t> highlighted_edges,
                           const RasterView& view = {});

}  // namespace acsmesh
