#pragma once
// PlyHeader: the parsed text header of a PLY file (format, elements, their properties) and the
// byte offset where the element data begins. Parsing validates everything that can be checked
// before touching the data: magic, format, scalar types, and the vertex/face counts against
// ReadLimits, so the body reader can trust the layout it is given.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "acsmesh/mesh_io.hpp"

namespace acsmesh::io {

enum class PlyType : std::uint8_t {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kFloat32,
  kFloat64
};

// Size in bytes of one value of the type in binary PLY.
std::size_t ply_type_size(PlyType type);
// True for the two floating-point types.
bool ply_type_is_float(PlyType type);
// Canonical PLY name of the type ("uchar", "float", ...).
const char* ply_type_name(PlyType type);

enum class PlyEncoding : std::uint8_t { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // value type (the item type for lists)
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only; always an integer type
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t header_line = 0;  // line of the "element" declaration, for messages

  // Index of the property with this name, or -1.
  int find(std::string_view property_name) const;
  bool all_scalar() const;
  // Bytes of one record in binary when every list is empty (a lower bound on the record size).
  std::size_t min_binary_size() const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // first byte after the "end_header" line
  std::size_t data_line = 0;    // line number of the first data line (ASCII messages)
};

// Parses and validates the header; throws InputError (located by line) on any problem.
PlyHeader parse_ply_header(std::string_view bytes, std::string_view source,
                           const ReadLimits& limits);

}  // namespace acsmesh::io
