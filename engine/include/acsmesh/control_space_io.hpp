#pragma once
// Control-space files: a versioned, checksummed little-endian binary format for
// OctreeControlSpace (round trip bit-exact) and a VTK .vtu export of any ControlSpace (leaves as
// hexahedra, T and sizes at the nodes) for ParaView. Byte layout: docs/control-space.md.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "acsmesh/octree_control_space.hpp"

namespace acsmesh {

// Bounds checked against the declared counts before anything is allocated.
struct ControlSpaceReadLimits {
  std::size_t max_bytes = std::size_t{1} << 32;
  std::size_t max_cells = 200'000'000;
  std::size_t max_nodes = 100'000'000;
};

inline constexpr std::uint32_t kControlSpaceFormatVersion = 1;

// The binary image of cs.
std::vector<std::uint8_t> serialize_control_space(const OctreeControlSpace& cs);
// Parses and validates bytes (magic, version, sizes, checksum, structure, finite SPD tensors);
// InputError naming source and byte offset otherwise.
OctreeControlSpace deserialize_control_space(std::span<const std::uint8_t> bytes,
                                             const std::string& source = "control space",
                                             const ControlSpaceReadLimits& limits = {});

// 64-bit FNV-1a of bytes (the format's checksum).
std::uint64_t control_space_checksum(std::span<const std::uint8_t> bytes);

// Writes serialize_control_space(cs) to path; InputError(kIo) on failure.
void save_control_space(const OctreeControlSpace& cs, const std::filesystem::path& path);
// Reads and deserializes path (size checked against limits before reading).
OctreeControlSpace load_control_space(const std::filesystem::path& path,
                                      const ControlSpaceReadLimits& limits = {});

// VTK XML UnstructuredGrid (ASCII) of the leaves as hexahedra with point data T (9 comps),
// sizes (3, ascending), h_min, h_max and cell data depth.
std::string control_space_vtu(const ControlSpace& cs);
// Writes control_space_vtu(cs) to path; InputError(kIo) on failure.
void write_control_space_vtu(const ControlSpace& cs, const std::filesystem::path& path);

}  // namespace acsmesh
