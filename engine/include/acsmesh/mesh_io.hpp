#pragma once
// Reading and writing meshes in OBJ, OFF, PLY, STL and Draco, from files or from bytes.
// Readers keep polygons and throw InputError (naming the source, line or byte offset and the
// problem) on bad input; every size is checked against ReadLimits before it is allocated.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "acsmesh/polygon_soup.hpp"

namespace acsmesh {

enum class MeshFormat { kObj, kOff, kPly, kStl, kDraco };

// Lower-case name ("obj", "off", "ply", "stl", "drc").
const char* to_string(MeshFormat format);
// Format named by a file extension (case-insensitive, ".drc" and ".draco" for Draco).
std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path);
// Format recognised from the first bytes (Draco magic, "ply", "OFF", binary STL size rule...).
std::optional<MeshFormat> format_from_content(std::string_view bytes);

struct ReadLimits {
  std::size_t max_vertices = 50'000'000;
  std::size_t max_faces = 50'000'000;
  std::size_t max_face_degree = 4096;
  std::size_t max_bytes = std::size_t{4} << 30;
};

struct WriteOptions {
  bool binary = true;           // PLY and STL: binary (little endian) or ASCII
  int draco_position_bits = 0;  // 0 = lossless float32 positions; else 1..30 quantization bits
  int draco_speed = 5;          // Draco encoder/decoder speed, 0 (smallest) .. 10 (fastest)
  bool draco_preserve_polygons = true;
};

// Parses bytes of a known format; source names the data in error messages.
PolygonSoup read_mesh_bytes(std::string_view bytes, MeshFormat format, std::string_view source,
                            const ReadLimits& limits = {});
// Reads a file; the format comes from the content when recognisable, else from the extension.
PolygonSoup read_mesh_file(const std::filesystem::path& path, const ReadLimits& limits = {});

std::string write_mesh_bytes(const PolygonSoup& soup, MeshFormat format,
                             const WriteOptions& options = {});
// Writes a file in the format of its extension (InputError kUnknownFormat for others).
void write_mesh_file(const std::filesystem::path& path, const PolygonSoup& soup,
                     const WriteOptions& options = {});

}  // namespace acsmesh
