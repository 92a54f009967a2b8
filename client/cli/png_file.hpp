#pragma once
// Writing RGB images as PNG files (libpng), for `acsmesh render`.

#include <string>

#include "acsmesh/mesh_rasterizer.hpp"

namespace acsmesh::cli {

// Writes image to path as an 8-bit RGB PNG; throws std::runtime_error naming the file on failure.
void write_png_file(const std::string& path, const RasterImage& image);

}  // namespace acsmesh::cli
