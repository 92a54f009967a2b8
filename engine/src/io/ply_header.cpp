#include "io/ply_header.hpp"

#include <array>
#include <utility>

#include "acsmesh/input_error.hpp"
#include "io/text_scanner.hpp"

namespace acsmesh::io {

namespace {

using Kind = InputError::Kind;

struct TypeName {
  std::string_view name;
  PlyType type;
};

// Both the original names and the sized aliases of PLY 1.0 as written by common tools.
constexpr std::array<TypeName, 16> kTypeNames{{
    {"char", PlyType::kInt8},
    {"int8", PlyType::kInt8},
    {"uchar", PlyType::kUint8},
    {"uint8", PlyType::kUint8},
    {"short", PlyType::kInt16},
    {"int16", PlyType::kInt16},
    {"ushort", PlyType::kUint16},
    {"uint16", PlyType::kUint16},
    {"int", PlyType::kInt32},
    {"int32", PlyType::kInt32},
    {"uint", PlyType::kUint32},
    {"uint32", PlyType::kUint32},
    {"float", PlyType::kFloat32},
    {"float32", PlyType::kFloat32},
    {"double", PlyType::kFloat64},
    {"float64", PlyType::kFloat64},
}};

PlyType parse_type(TextScanner& sc, std::string_view tok) {
  if (tok.empty()) sc.fail(Kind::kMalformed, "property line ends before its type");
  for (const TypeName& t : kTypeNames) {
    if (t.name == tok) return t.type;
  }
  sc.fail(Kind::kMalformed, "unknown PLY property type '" + std::string(tok.substr(0, 40)) +
                                "' (expected char, uchar, short, ushort, int, uint, float, "
                                "double or int8..float64)");
}

bool is_face_index_list(const PlyProperty& p) {
  return p.name == "vertex_indices" || p.name == "vertex_index";
}

}  // namespace

std::size_t ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

bool ply_type_is_float(PlyType type) {
  return type == PlyType::kFloat32 || type == PlyType::kFloat64;
}

const char* ply_type_name(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
      return "char";
    case PlyType::kUint8:
      return "uchar";
    case PlyType::kInt16:
      return "short";
    case PlyType::kUint16:
      return "ushort";
    case PlyType::kInt32:
      return "int";
    case PlyType::kUint32:
      return "uint";
    case PlyType::kFloat32:
      return "float";
    case PlyType::kFloat64:
      return "double";
  }
  return "?";
}

int PlyElement::find(std::string_view property_name) const {
  for (std::size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].name == property_name) return static_cast<int>(i);
  }
  return -1;
}

bool PlyElement::all_scalar() const {
  for (const PlyProperty& p : properties) {
    if (p.is_list) return false;
  }
  return true;
}

std::size_t PlyElement::min_binary_size() const {
  std::size_t n = 0;
  for (const PlyProperty& p : properties) n += ply_type_size(p.is_list ? p.count_type : p.type);
  return n;
}

PlyHeader parse_ply_header(std::string_view bytes, std::string_view source,
                           const ReadLimits& limits) {
  TextScanner sc(bytes, source);
  PlyHeader header;

  if (sc.token() != "ply" || !sc.at_line_end()) {
    throw InputError(Kind::kUnknownFormat, std::string(source), "byte 0",
                     "not a PLY file: it must begin with the line 'ply'");
  }

  bool have_format = false;
  bool have_end = false;
  while (sc.next_line()) {
    std::string_view keyword = sc.token();
    if (keyword.empty()) continue;  // tolerate blank header lines
    if (keyword == "comment" || keyword == "obj_info") {
      sc.rest_of_line();
      continue;
    }
    if (keyword == "end_header") {
      if (!have_format) sc.fail(Kind::kMalformed, "end_header before the format line");
      // The data begins after this line's end (LF or CRLF).
      sc.rest_of_line();
      header.data_line = sc.line() + 1;
      sc.next_line();
      header.data_offset = sc.offset();
      have_end = true;
      break;
    }
    if (keyword == "format") {
      if (have_format) sc.fail(Kind::kMalformed, "second format line");
      std::string_view enc = sc.token();
      std::string_view version = sc.token();
      if (enc == "ascii") {
        header.encoding = PlyEncoding::kAscii;
      } else if (enc == "binary_little_endian") {
        header.encoding = PlyEncoding::kBinaryLittleEndian;
      } else if (enc == "binary_big_endian") {
        header.encoding = PlyEncoding::kBinaryBigEndian;
      } else {
        sc.fail(Kind::kUnknownFormat,
                "unknown PLY format '" + std::string(enc.substr(0, 40)) +
                    "' (expected ascii, binary_little_endian or binary_big_endian)");
      }
      if (version != "1.0" && version != "1") {
        sc.fail(Kind::kUnknownFormat,
                "unsupported PLY version '" + std::string(version.substr(0, 40)) + "' (only 1.0)");
      }
      if (!sc.at_line_end()) sc.fail(Kind::kMalformed, "extra tokens after the format line");
      have_format = true;
      continue;
    }
    if (keyword == "element") {
      PlyElement el;
      std::string_view name = sc.token();
      if (name.empty()) sc.fail(Kind::kMalformed, "element line without a name");
      el.name = std::string(name);
      std::int64_t count = sc.to_int(sc.token(), "element count");
      if (count < 0) sc.fail(Kind::kMalformed, "negative count for element '" + el.name + "'");
      el.count = static_cast<std::uint64_t>(count);
      el.header_line = sc.line();
      if (!sc.at_line_end()) sc.fail(Kind::kMalformed, "extra tokens after the element line");
      for (const PlyElement& other : header.elements) {
        if (other.name == el.name) sc.fail(Kind::kMalformed, "second element '" + el.name + "'");
      }
      // Refuse absurd sizes here, before any reader could reserve memory for them.
      if (el.name == "vertex" && el.count > limits.max_vertices) {
        sc.fail(Kind::kTooLarge, "header declares " + std::to_string(el.count) +
                                     " vertices, above the limit of " +
                                     std::to_string(limits.max_vertices));
      }
      if (el.name == "face" && el.count > limits.max_faces) {
        sc.fail(Kind::kTooLarge, "header declares " + std::to_string(el.count) +
                                     " faces, above the limit of " +
                                     std::to_string(limits.max_faces));
      }
      header.elements.push_back(std::move(el));
      continue;
    }
    if (keyword == "property") {
      if (header.elements.empty()) sc.fail(Kind::kMalformed, "property before any element");
      PlyElement& el = header.elements.back();
      PlyProperty prop;
      std::string_view tok = sc.token();
      if (tok == "list") {
        prop.is_list = true;
        prop.count_type = parse_type(sc, sc.token());
        if (ply_type_is_float(prop.count_type)) {
          sc.fail(Kind::kMalformed, "list count type must be an integer type, not " +
                                        std::string(ply_type_name(prop.count_type)));
        }
        prop.type = parse_type(sc, sc.token());
      } else {
        prop.type = parse_type(sc, tok);
      }
      std::string_view name = sc.token();
      if (name.empty()) sc.fail(Kind::kMalformed, "property line without a name");
      prop.name = std::string(name);
      if (!sc.at_line_end()) sc.fail(Kind::kMalformed, "extra tokens after the property line");
      if (el.find(prop.name) >= 0) {
        sc.fail(Kind::kMalformed,
                "element '" + el.name + "' declares property '" + prop.name + "' twice");
      }
      if (el.name == "vertex" && prop.is_list &&
          (prop.name == "x" || prop.name == "y" || prop.name == "z")) {
        sc.fail(Kind::kMalformed, "vertex property '" + prop.name + "' must be a scalar");
      }
      if (el.name == "face" && is_face_index_list(prop)) {
        if (!prop.is_list)
          sc.fail(Kind::kMalformed, "face property '" + prop.name + "' must be a list");
        if (ply_type_is_float(prop.type)) {
          sc.fail(Kind::kMalformed, "face vertex indices must have an integer type, not " +
                                        std::string(ply_type_name(prop.type)));
        }
      }
      el.properties.push_back(std::move(prop));
      continue;
    }
    sc.fail(Kind::kMalformed,
            "unknown PLY header keyword '" + std::string(keyword.substr(0, 40)) + "'");
  }
  if (!have_end) {
    sc.fail(Kind::kTruncated, "the PLY header has no end_header line");
  }

  // Layout checks that need the whole header.
  for (const PlyElement& el : header.elements) {
    if (el.name == "vertex") {
      for (const char* axis : {"x", "y", "z"}) {
        if (el.find(axis) < 0) {
          throw InputError(Kind::kMalformed, std::string(source),
                           "line " + std::to_string(el.header_line),
                           std::string("vertex element has no property '") + axis + "'");
        }
      }
    } else if (el.name == "face" && el.count > 0) {
      int lists = 0;
      for (const PlyProperty& p : el.properties) lists += is_face_index_list(p) ? 1 : 0;
      if (lists == 0) {
        throw InputError(Kind::kMalformed, std::string(source),
                         "line " + std::to_string(el.header_line),
                         "face element has no list property vertex_indices (or vertex_index)");
      }
      if (lists > 1) {
        throw InputError(Kind::kMalformed, std::string(source),
                         "line " + std::to_string(el.header_line),
                         "face element has both vertex_indices and vertex_index");
      }
    }
  }
  return header;
}

}  // namespace acsmesh::io
