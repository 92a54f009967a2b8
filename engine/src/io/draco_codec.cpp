#include "acsmesh/draco_codec.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <draco/attributes/point_attribute.h>
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>

#include "acsmesh/input_error.hpp"
#include "io/draco_encoding.hpp"
#include "io/draco_header_guard.hpp"
#include "io/polygon_merge.hpp"

namespace acsmesh {
namespace {

using Kind = InputError::Kind;

constexpr const char* kAddedEdgesName = "added_edges";  // Draco's own preserve-polygons name
constexpr const char* kSchemaKey = "acsmesh_schema";
constexpr int kSchemaVersion = 1;

// ---------------------------------------------------------------------------------------------
// Encoding

struct Triangulation {
  std::vector<std::array<std::uint32_t, 3>> tris;  // soup vertex ids
  std::vector<std::uint8_t> added;                 // per corner: opposite edge is a fan chord
};

// Fans each polygon from its first corner. Cyclically repeated corners are skipped and faces
// with < 3 distinct corners dropped; polygons that still repeat a vertex get no added-edge flags
// (they could not be rebuilt as simple loops) and lose their degenerate fan triangles.
Triangulation triangulate_fans(const PolygonSoup& soup, bool flag_added) {
  Triangulation out;
  out.tris.reserve(
      soup.corners.size() >= 2 * soup.num_faces() ? soup.corners.size() - 2 * soup.num_faces() : 0);
  std::vector<std::uint32_t> ring;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    ring.clear();
    for (std::uint32_t v : soup.face(f)) {
      if (v >= soup.points.size()) {
        throw InputError(Kind::kIndexOutOfRange, "encode_draco", "face " + std::to_string(f),
                         "corner index " + std::to_string(v) + " but the soup has " +
                             std::to_string(soup.points.size()) + " points");
      }
      if (ring.empty() || ring.back() != v) ring.push_back(v);
    }
    while (ring.size() > 1 && ring.back() == ring.front()) ring.pop_back();
    if (ring.size() < 3) continue;
    std::vector<std::uint32_t> sorted(ring);
    std::sort(sorted.begin(), sorted.end());
    const bool simple = std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
    const std::size_t fan = ring.size() - 2;
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) {
      const std::array<std::uint32_t, 3> t{ring[0], ring[i], ring[i + 1]};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      out.tris.push_back(t);
      // Draco's convention (obj_decoder.cc IsNewEdge): corner 1 of every fan triangle but the
      // last faces the chord ring[0]-ring[i+1].
      const bool chord = flag_added && simple && i != fan;
      out.added.insert(out.added.end(), {0, static_cast<std::uint8_t>(chord ? 1 : 0), 0});
    }
  }
  return out;
}

void check_write_options(const WriteOptions& options) {
  if (options.draco_position_bits < 0 || options.draco_position_bits > 30) {
    throw InputError(
        Kind::kInvalidParameter, "encode_draco", "draco_position_bits",
        "must be 0 (lossless) or 1..30, got " + std::to_string(options.draco_position_bits));
  }
  if (options.draco_speed < 0 || options.draco_speed > 10) {
    throw InputError(Kind::kInvalidParameter, "encode_draco", "draco_speed",
                     "must be 0..10, got " + std::to_string(options.draco_speed));
  }
}

}  // namespace

namespace io {

std::string encode_draco_with_method(const PolygonSoup& soup, const WriteOptions& options,
                                     DracoMethod method) {
  check_write_options(options);
  const Triangulation tri = triangulate_fans(soup, options.draco_preserve_polygons);
  const bool any_added = std::find(tri.added.begin(), tri.added.end(), 1) != tri.added.end();
  if (soup.points.size() > std::numeric_limits<std::uint32_t>::max() / 2 ||
      tri.tris.size() > std::numeric_limits<std::uint32_t>::max() / 3) {
    throw InputError(Kind::kTooLarge, "encode_draco", "", "too many points or faces for Draco");
  }

  // Draco vertices: referenced soup points only (in soup order); points: one per vertex, or
  // one per (vertex, flag) pair when the per-corner added-edges attribute splits them.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> vertex_of(soup.points.size(), kNone);
  for (const auto& t : tri.tris) {
    for (std::uint32_t v : t) vertex_of[v] = 0;
  }
  std::uint32_t num_vertices = 0;
  for (auto& v : vertex_of) {
    if (v != kNone) v = num_vertices++;
  }
  std::vector<std::uint32_t> point_of(std::size_t{num_vertices} * (any_added ? 2 : 1), kNone);
  std::vector<std::uint32_t> point_vertex;
  std::vector<std::uint8_t> point_flag;
  draco::Mesh mesh;
  mesh.SetNumFaces(tri.tris.size());
  for (std::size_t t = 0; t < tri.tris.size(); ++t) {
    draco::Mesh::Face face;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = vertex_of[tri.tris[t][c]];
      const std::uint8_t flag = any_added ? tri.added[3 * t + c] : 0;
      std::uint32_t& p = point_of[any_added ? 2 * std::size_t{v} + flag : v];
      if (p == kNone) {
        p = static_cast<std::uint32_t>(point_vertex.size());
        point_vertex.push_back(v);
        point_flag.push_back(flag);
      }
      face[c] = draco::PointIndex(p);
    }
    mesh.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(t)), face);
  }
  mesh.set_num_points(static_cast<std::uint32_t>(point_vertex.size()));

  auto metadata = std::make_unique<draco::GeometryMetadata>();
  metadata->AddEntryInt(kSchemaKey, kSchemaVersion);
  mesh.AddMetadata(std::move(metadata));

  draco::GeometryAttribute pos_desc;
  pos_desc.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
                sizeof(float) * 3, 0);
  // Explicit point -> value mapping: point ids follow first use in the faces, values soup order.
  const int pos_id = mesh.AddAttribute(pos_desc, /*identity_mapping=*/false, num_vertices);
  draco::PointAttribute* pos = mesh.attribute(pos_id);
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    if (vertex_of[i] == kNone) continue;
    const Eigen::Vector3d& p = soup.points[i];
    if (!p.allFinite()) {
      throw InputError(Kind::kNonFinite, "encode_draco", "point " + std::to_string(i),
                       "coordinate is NaN or infinite");
    }
    // Draco stores float32: doubles are rounded to the nearest float here.
    const std::array<float, 3> xyz{static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())};
    if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
      throw InputError(Kind::kNonFinite, "encode_draco", "point " + std::to_string(i),
                       "coordinate overflows float32");
    }
    pos->SetAttributeValue(draco::AttributeValueIndex(vertex_of[i]), xyz.data());
  }
  for (std::size_t p = 0; p < point_vertex.size(); ++p) {
    pos->SetPointMapEntry(draco::PointIndex(static_cast<std::uint32_t>(p)),
                          draco::AttributeValueIndex(point_vertex[p]));
  }
  if (any_added) {
    draco::GeometryAttribute flag_desc;
    flag_desc.Init(draco::GeometryAttribute::GENERIC, nullptr, 1, draco::DT_UINT8, false, 1, 0);
    const int flag_id = mesh.AddAttribute(flag_desc, /*identity_mapping=*/false, 2);
    draco::PointAttribute* flags = mesh.attribute(flag_id);
    for (const std::uint8_t value : {std::uint8_t{0}, std::uint8_t{1}}) {
      flags->SetAttributeValue(draco::AttributeValueIndex(value), &value);
    }
    for (std::size_t p = 0; p < point_flag.size(); ++p) {
      flags->SetPointMapEntry(draco::PointIndex(static_cast<std::uint32_t>(p)),
                              draco::AttributeValueIndex(point_flag[p]));
    }
    auto flag_md = std::make_unique<draco::AttributeMetadata>();
    flag_md->AddEntryString("name", kAddedEdgesName);
    mesh.AddAttributeMetadata(flag_id, std::move(flag_md));
  }

  draco::Encoder encoder;
  if (options.draco_position_bits > 0) {
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION,
                                     options.draco_position_bits);
  }
  encoder.SetSpeedOptions(options.draco_speed, options.draco_speed);
  encoder.SetEncodingMethod(method == DracoMethod::kEdgebreaker ? draco::MESH_EDGEBREAKER_ENCODING
                                                                : draco::MESH_SEQUENTIAL_ENCODING);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) {
    throw InputError(Kind::kInvalidParameter, "encode_draco", "",
                     "Draco encoder failed: " + status.error_msg_string());
  }
  return std::string(buffer.data(), buffer.size());
}

}  // namespace io

std::string encode_draco(const PolygonSoup& soup, const WriteOptions& options) {
  return io::encode_draco_with_method(soup, options, io::kDefaultDracoMethod);
}

// ---------------------------------------------------------------------------------------------
// Decoding

namespace {

[[noreturn]] void fail(Kind kind, std::string_view source, std::string location,
                       std::string detail) {
  throw InputError(kind, std::string(source), std::move(location), std::move(detail));
}

bool whitelisted_position_type(draco::DataType dt) {
  switch (dt) {
    case draco::DT_FLOAT32:
    case draco::DT_FLOAT64:
    case draco::DT_INT8:
    case draco::DT_UINT8:
    case draco::DT_INT16:
    case draco::DT_UINT16:
    case draco::DT_INT32:
    case draco::DT_UINT32:
      return true;
    default:  // DT_BOOL (UB on load of a non-0/1 byte), 64-bit ints, DT_INVALID, unknown values
      return false;
  }
}

template <typename T>
double load_component(const std::uint8_t* address, int component) {
  T value;
  std::memcpy(&value, address + sizeof(T) * component, sizeof(T));
  return static_cast<double>(value);
}

double read_component(draco::DataType dt, const std::uint8_t* address, int component) {
  switch (dt) {
    case draco::DT_FLOAT32:
      return load_component<float>(address, component);
    case draco::DT_FLOAT64:
      return load_component<double>(address, component);
    case draco::DT_INT8:
      return load_component<std::int8_t>(address, component);
    case draco::DT_UINT8:
      return load_component<std::uint8_t>(address, component);
    case draco::DT_INT16:
      return load_component<std::int16_t>(address, component);
    case draco::DT_UINT16:
      return load_component<std::uint16_t>(address, component);
    case draco::DT_INT32:
      return load_component<std::int32_t>(address, component);
    case draco::DT_UINT32:
      return load_component<std::uint32_t>(address, component);
    default:
      return std::numeric_limits<double>::quiet_NaN();  // unreachable after whitelist
  }
}

// Checks that every point maps to a stored value and that the values fit the buffer, so that
// mapped_index() and GetAddress() stay in bounds whatever the bytes said.
void check_attribute_storage(const draco::PointAttribute& att, std::size_t num_points,
                             std::size_t value_bytes, std::string_view source, const char* what) {
  if (att.buffer() == nullptr || att.byte_stride() < static_cast<std::int64_t>(value_bytes) ||
      att.byte_offset() < 0) {
    fail(Kind::kMalformed, source, "", std::string(what) + " attribute has no valid storage");
  }
  const std::uint64_t need = static_cast<std::uint64_t>(att.byte_offset()) +
                             static_cast<std::uint64_t>(att.byte_stride()) * att.size();
  if (need > att.buffer()->data_size()) {
    fail(Kind::kMalformed, source, "", std::string(what) + " attribute storage is too small");
  }
  if (!att.is_mapping_identity() && att.indices_map_size() < num_points) {
    fail(Kind::kMalformed, source, "",
         std::string(what) + " attribute maps fewer points than the mesh has");
  }
}

std::unique_ptr<draco::Mesh> run_libdraco(std::string_view bytes, std::string_view source) {
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  auto where = [&] {
    const char* head = buffer.data_head();
    const bool inside = head >= bytes.data() && head <= bytes.data() + bytes.size();
    return inside ? "byte " + std::to_string(head - bytes.data()) : std::string();
  };
  try {
    draco::Decoder decoder;
    auto result = decoder.DecodeMeshFromBuffer(&buffer);
    if (!result.ok()) {
      fail(Kind::kMalformed, source, where(),
           "Draco decoder failed: " + result.status().error_msg_string());
    }
    return std::move(result).value();
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    fail(Kind::kTooLarge, source, where(), "Draco decoding ran out of memory");
  } catch (const std::length_error&) {
    fail(Kind::kTooLarge, source, where(), "Draco decoding asked for an impossible allocation");
  } catch (...) {
    fail(Kind::kMalformed, source, where(), "Draco decoder failed with an exception");
  }
}

}  // namespace

PolygonSoup decode_draco(std::string_view bytes, std::string_view source,
                         const ReadLimits& limits) {
  if (bytes.size() > limits.max_bytes) {
    fail(Kind::kTooLarge, source, "byte 0",
         "Draco data of " + std::to_string(bytes.size()) + " bytes, above the limit of " +
             std::to_string(limits.max_bytes));
  }
  io::inspect_draco_header(bytes, source, limits);
  const std::unique_ptr<draco::Mesh> mesh = run_libdraco(bytes, source);

  const draco::PointAttribute* pos = mesh->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (pos == nullptr) fail(Kind::kMalformed, source, "", "Draco mesh has no POSITION attribute");
  if (pos->num_components() != 3) {
    fail(Kind::kMalformed, source, "",
         "POSITION has " + std::to_string(pos->num_components()) + " components, expected 3");
  }
  const draco::DataType dt = pos->data_type();
  if (!whitelisted_position_type(dt)) {
    fail(Kind::kMalformed, source, "",
         "POSITION has data type " + std::to_string(static_cast<int>(dt)) +
             ", not a float or 8..32-bit integer type");
  }
  const std::size_t num_points = mesh->num_points();
  const std::size_t component_bytes = static_cast<std::size_t>(draco::DataTypeLength(dt));
  check_attribute_storage(*pos, num_points, 3 * component_bytes, source, "POSITION");

  // Optional added-edges attribute (found like Draco's own decoder: by its metadata name).
  const draco::PointAttribute* added = nullptr;
  if (const int id = mesh->GetAttributeIdByMetadataEntry("name", kAddedEdgesName); id >= 0) {
    added = mesh->attribute(id);
    if (added != nullptr && added->data_type() == draco::DT_UINT8 && added->num_components() == 1) {
      check_attribute_storage(*added, num_points, 1, source, "added_edges");
    } else {
      added = nullptr;  // not the convention: keep the triangles
    }
  }

  // Weld points into vertices by their position value. When positions are stored one per
  // point (sequential bitstreams, and edgebreaker at speed >= 6, which builds one connectivity
  // for all attributes) and another attribute exists, that attribute's seams have split points
  // into copies with separate position values; those are welded again by exact (bit-identical)
  // coordinates. Coincident distinct vertices then merge too (preprocessing would anyway).
  const bool weld_exact = mesh->num_attributes() > 1 && pos->size() >= num_points;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const std::size_t num_values = pos->size();
  std::vector<std::uint32_t> vertex_of_value(num_values, kNone);
  PolygonSoup soup;
  auto value_of = [&](draco::PointIndex p, std::size_t face) {
    if (p.value() >= num_points) {
      fail(Kind::kIndexOutOfRange, source, "face " + std::to_string(face),
           "point " + std::to_string(p.value()) + " of " + std::to_string(num_points));
    }
    const draco::AttributeValueIndex v = pos->mapped_index(p);
    if (v.value() >= num_values) {
      fail(Kind::kIndexOutOfRange, source, "face " + std::to_string(face),
           "position value " + std::to_string(v.value()) + " of " + std::to_string(num_values));
    }
    return v.value();
  };
  const std::size_t num_faces = mesh->num_faces();
  for (std::size_t f = 0; f < num_faces; ++f) {
    const auto& face = mesh->face(draco::FaceIndex(static_cast<std::uint32_t>(f)));
    for (int c = 0; c < 3; ++c) vertex_of_value[value_of(face[c], f)] = 0;
  }
  std::unordered_map<std::string, std::uint32_t> by_coordinates;
  for (std::size_t v = 0; v < num_values; ++v) {
    if (vertex_of_value[v] == kNone) continue;
    const std::uint8_t* address =
        pos->GetAddress(draco::AttributeValueIndex(static_cast<std::uint32_t>(v)));
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = read_component(dt, address, k);
    if (!p.allFinite()) {
      fail(Kind::kNonFinite, source, "position " + std::to_string(v),
           "coordinate is NaN or infinite");
    }
    if (weld_exact) {
      std::string key(reinterpret_cast<const char*>(address), 3 * component_bytes);
      const auto [it, inserted] =
          by_coordinates.emplace(std::move(key), static_cast<std::uint32_t>(soup.points.size()));
      vertex_of_value[v] = it->second;
      if (!inserted) continue;
    } else {
      vertex_of_value[v] = static_cast<std::uint32_t>(soup.points.size());
    }
    soup.points.push_back(p);
  }
  if (soup.points.size() > limits.max_vertices) {
    fail(Kind::kTooLarge, source, "",
         "decoded " + std::to_string(soup.points.size()) + " vertices, above the limit of " +
             std::to_string(limits.max_vertices));
  }

  // Triangles over welded vertices; ones that collapse (quantization, exact welding) are dropped.
  std::vector<std::array<std::uint32_t, 3>> tris;
  std::vector<std::uint8_t> added_corner;
  tris.reserve(num_faces);
  added_corner.reserve(3 * num_faces);
  for (std::size_t f = 0; f < num_faces; ++f) {
    const auto& face = mesh->face(draco::FaceIndex(static_cast<std::uint32_t>(f)));
    std::array<std::uint32_t, 3> t{};
    for (int c = 0; c < 3; ++c) t[c] = vertex_of_value[value_of(face[c], f)];
    const std::size_t distinct = 1 + (t[1] != t[0]) + (t[2] != t[0] && t[2] != t[1]);
    if (distinct < 3) {
      soup.repeated_corners_dropped += 3 - distinct;
      continue;
    }
    tris.push_back(t);
    for (int c = 0; c < 3; ++c) {
      std::uint8_t flag = 0;
      if (added != nullptr) {
        const draco::AttributeValueIndex av = added->mapped_index(face[c]);
        if (av.value() < added->size()) flag = *added->GetAddress(av) != 0;
      }
      added_corner.push_back(flag);
    }
  }
  if (tris.empty()) fail(Kind::kDegenerate, source, "", "Draco mesh has no usable face");
  io::merge_flagged_triangles(tris, added_corner, limits.max_face_degree, source, soup);
  return soup;
}

}  // namespace acsmesh
