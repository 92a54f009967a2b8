#include "io/ply_format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "io/byte_reader.hpp"
#include "io/ply_header.hpp"
#include "io/soup_builder.hpp"
#include "io/text_scanner.hpp"
#include "mesh/memory_advice.hpp"

namespace acsmesh::io {

namespace {

using Kind = InputError::Kind;

// ---------------------------------------------------------------------------------------------
// Shared pieces

// Converts without UB: NaN and out-of-range values become -1, which every caller rejects.
inline std::int64_t float_to_int(double v) {
  return v >= -9.0e18 && v <= 9.0e18 ? static_cast<std::int64_t>(v) : -1;
}

// Reads a value of a runtime type as R; the switch is per value but there is no virtual call,
// and the common float/double layouts take templated loops instead. Floats read as integers
// go through float_to_int (the header parser rejects float index types anyway).
template <typename R, bool kBig>
R load_as(const char* p, PlyType t) {
  auto convert = [](auto v) -> R {
    if constexpr (std::is_integral_v<R> && std::is_floating_point_v<decltype(v)>) {
      return float_to_int(v);
    } else {
      return static_cast<R>(v);
    }
  };
  switch (t) {
    case PlyType::kInt8:
      return convert(load<std::int8_t, kBig>(p));
    case PlyType::kUint8:
      return convert(load<std::uint8_t, kBig>(p));
    case PlyType::kInt16:
      return convert(load<std::int16_t, kBig>(p));
    case PlyType::kUint16:
      return convert(load<std::uint16_t, kBig>(p));
    case PlyType::kInt32:
      return convert(load<std::int32_t, kBig>(p));
    case PlyType::kUint32:
      return convert(load<std::uint32_t, kBig>(p));
    case PlyType::kFloat32:
      return convert(load<float, kBig>(p));
    case PlyType::kFloat64:
      return convert(load<double, kBig>(p));
  }
  return R{};
}

template <bool kBig>
double load_as_double(const char* p, PlyType t) {
  return load_as<double, kBig>(p, t);
}

template <bool kBig>
std::int64_t load_as_int(const char* p, PlyType t) {
  return load_as<std::int64_t, kBig>(p, t);
}

const char* axis_name(int axis) {
  return axis == 0 ? "x" : axis == 1 ? "y" : "z";
}

std::string of(std::uint64_t i, std::uint64_t n) {
  return std::to_string(i) + " of " + std::to_string(n);
}

// face_start holds 32-bit offsets, so the corner total must stay below 2^32.
constexpr std::size_t kMaxCorners = std::numeric_limits<std::uint32_t>::max();

// Appends a face with repeated corners; see append_face.
bool append_face_slow(PolygonSoup& soup, std::uint32_t* ids, std::size_t n);

// Appends a face after dropping consecutive repeated corners (cyclically: "a b c a" has a
// repeat across the wrap). Returns false when fewer than 3 distinct vertices remain.
inline bool append_face(PolygonSoup& soup, std::uint32_t* ids, std::size_t n) {
  if (n == 3 && ids[0] != ids[1] && ids[1] != ids[2] && ids[0] != ids[2]) [[likely]] {
    soup.corners.insert(soup.corners.end(), ids, ids + 3);
    soup.face_start.push_back(static_cast<std::uint32_t>(soup.corners.size()));
    return true;
  }
  return append_face_slow(soup, ids, n);
}

bool append_face_slow(PolygonSoup& soup, std::uint32_t* ids, std::size_t n) {
  std::size_t m = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (m == 0 || ids[k] != ids[m - 1]) ids[m++] = ids[k];
  }
  while (m > 1 && ids[m - 1] == ids[0]) --m;
  soup.repeated_corners_dropped += n - m;
  // "a b a b" has no consecutive repeat but only two distinct vertices.
  std::size_t distinct = m == 0 ? 0 : 1;
  std::uint32_t second = 0;
  for (std::size_t k = 1; k < m && distinct < 3; ++k) {
    if (ids[k] == ids[0]) continue;
    if (distinct == 1) {
      second = ids[k];
      distinct = 2;
    } else if (ids[k] != second) {
      distinct = 3;
    }
  }
  if (distinct < 3) return false;
  soup.corners.insert(soup.corners.end(), ids, ids + m);
  soup.face_start.push_back(static_cast<std::uint32_t>(soup.corners.size()));
  return true;
}

// How many records of at least min_size bytes can fit in `remaining` bytes: an upper bound that
// caps every reservation, so a hostile count never reserves more than the data could hold.
std::uint64_t max_records(std::size_t remaining, std::size_t min_size) {
  return min_size == 0 ? std::numeric_limits<std::uint64_t>::max() : remaining / min_size;
}

// ---------------------------------------------------------------------------------------------
// Binary body

template <bool kBig>
class BinaryBody {
 public:
  BinaryBody(std::string_view bytes, std::string_view source, const PlyHeader& header,
             const ReadLimits& limits, std::uint64_t num_vertices)
      : r_(bytes, source, header.data_offset), limits_(limits), num_vertices_(num_vertices) {}

  void read(const PlyHeader& header, PolygonSoup& soup) {
    for (const PlyElement& el : header.elements) {
      if (el.name == "vertex") {
        read_vertices(el, soup);
      } else if (el.name == "face") {
        read_faces(el, soup);
      } else {
        skip_element(el);
      }
    }
  }

 private:
  [[noreturn]] void truncated(const PlyElement& el, std::uint64_t index, std::size_t at) const {
    r_.fail_at(at, Kind::kTruncated,
               "data ends inside element '" + el.name + "' record " + of(index, el.count) +
                   " (file size " + std::to_string(r_.size()) + " bytes)");
  }

  // Skips one record with list properties, checking every length against the data.
  void skip_record(const PlyElement& el, std::uint64_t index) {
    const std::size_t start = r_.offset();
    for (const PlyProperty& p : el.properties) {
      if (!p.is_list) {
        if (r_.remaining() < ply_type_size(p.type)) truncated(el, index, start);
        r_.skip(ply_type_size(p.type), "");
        continue;
      }
      if (r_.remaining() < ply_type_size(p.count_type)) truncated(el, index, start);
      std::int64_t n = load_as_int<kBig>(r_.here(), p.count_type);
      r_.skip(ply_type_size(p.count_type), "");
      if (n < 0) {
        r_.fail(Kind::kMalformed, "negative list length " + std::to_string(n) + " in element '" +
                                      el.name + "' record " + of(index, el.count));
      }
      // n < 2^32 and a type size <= 8, so this cannot overflow.
      std::uint64_t bytes = static_cast<std::uint64_t>(n) * ply_type_size(p.type);
      if (r_.remaining() < bytes) truncated(el, index, start);
      r_.skip(static_cast<std::size_t>(bytes), "");
    }
  }

  void skip_element(const PlyElement& el) {
    if (el.properties.empty() || el.count == 0) return;
    if (el.all_scalar()) {
      const std::size_t stride = el.min_binary_size();
      if (el.count > max_records(r_.remaining(), stride)) {
        std::uint64_t k = r_.remaining() / stride;
        truncated(el, k, r_.offset() + static_cast<std::size_t>(k) * stride);
      }
      r_.skip(static_cast<std::size_t>(el.count) * stride, el.name);
      return;
    }
    // Every record has at least one count byte, so this loop is bounded by the data size.
    for (std::uint64_t i = 0; i < el.count; ++i) skip_record(el, i);
  }

  void check_finite(const Eigen::Vector3d& v, std::uint64_t index, std::size_t record_start,
                    const std::size_t* axis_offsets) const {
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(v[a])) {
        r_.fail_at(record_start + axis_offsets[a], Kind::kNonFinite,
                   std::string("vertex ") + std::to_string(index) + " coordinate " + axis_name(a) +
                       " is not finite (" + std::to_string(v[a]) + ")");
      }
    }
  }

  template <class T>
  void vertices_fixed_stride(PolygonSoup& soup, std::size_t stride, const std::size_t* off) {
    const char* base = r_.here();
    const std::size_t n = soup.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const char* p = base + i * stride;
      Eigen::Vector3d v(load<T, kBig>(p + off[0]), load<T, kBig>(p + off[1]),
                        load<T, kBig>(p + off[2]));
      if (!std::isfinite(v[0] + v[1] + v[2])) check_finite(v, i, r_.offset() + i * stride, off);
      soup.points[i] = v;
    }
  }

  void read_vertices(const PlyElement& el, PolygonSoup& soup) {
    const int ix[3] = {el.find("x"), el.find("y"), el.find("z")};
    if (el.all_scalar()) {
      // Fixed-size records: one bounds check for the element, then a strided loop.
      std::size_t off[3] = {0, 0, 0};
      std::size_t pos = 0;
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        for (int a = 0; a < 3; ++a) {
          if (static_cast<int>(k) == ix[a]) off[a] = pos;
        }
        pos += ply_type_size(el.properties[k].type);
      }
      const std::size_t stride = pos;
      if (el.count > max_records(r_.remaining(), stride)) {
        std::uint64_t k = r_.remaining() / stride;
        truncated(el, k, r_.offset() + static_cast<std::size_t>(k) * stride);
      }
      reserve_large(soup.points, static_cast<std::size_t>(el.count));
      soup.points.resize(static_cast<std::size_t>(el.count));
      const PlyType tx = el.properties[ix[0]].type;
      const bool same = tx == el.properties[ix[1]].type && tx == el.properties[ix[2]].type;
      if (same && tx == PlyType::kFloat32) {
        vertices_fixed_stride<float>(soup, stride, off);
      } else if (same && tx == PlyType::kFloat64) {
        vertices_fixed_stride<double>(soup, stride, off);
      } else {
        const PlyType t[3] = {tx, el.properties[ix[1]].type, el.properties[ix[2]].type};
        const char* base = r_.here();
        for (std::size_t i = 0; i < soup.points.size(); ++i) {
          const char* p = base + i * stride;
          Eigen::Vector3d v(load_as_double<kBig>(p + off[0], t[0]),
                            load_as_double<kBig>(p + off[1], t[1]),
                            load_as_double<kBig>(p + off[2], t[2]));
          check_finite(v, i, r_.offset() + i * stride, off);
          soup.points[i] = v;
        }
      }
      r_.skip(static_cast<std::size_t>(el.count) * stride, "vertex data");
      return;
    }
    // Vertex records with lists (rare): walk property by property.
    soup.points.reserve(static_cast<std::size_t>(
        std::min(el.count, max_records(r_.remaining(), el.min_binary_size()))));
    for (std::uint64_t i = 0; i < el.count; ++i) {
      const std::size_t start = r_.offset();
      Eigen::Vector3d v(0, 0, 0);
      std::size_t off[3] = {0, 0, 0};
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& p = el.properties[k];
        if (p.is_list) {
          if (r_.remaining() < ply_type_size(p.count_type)) truncated(el, i, start);
          std::int64_t n = load_as_int<kBig>(r_.here(), p.count_type);
          if (n < 0) r_.fail(Kind::kMalformed, "negative list length in vertex " + of(i, el.count));
          r_.skip(ply_type_size(p.count_type), "");
          std::uint64_t bytes = static_cast<std::uint64_t>(n) * ply_type_size(p.type);
          if (r_.remaining() < bytes) truncated(el, i, start);
          r_.skip(static_cast<std::size_t>(bytes), "");
          continue;
        }
        if (r_.remaining() < ply_type_size(p.type)) truncated(el, i, start);
        for (int a = 0; a < 3; ++a) {
          if (static_cast<int>(k) == ix[a]) {
            v[a] = load_as_double<kBig>(r_.here(), p.type);
            off[a] = r_.offset() - start;
          }
        }
        r_.skip(ply_type_size(p.type), "");
      }
      check_finite(v, i, start, off);
      soup.points.push_back(v);
    }
  }

  // Validates one index read from the file; `at` is its byte offset. The message is built in
  // a separate cold function so that this check inlines into the face loops.
  template <class I>
  std::uint32_t check_index(I value, std::uint64_t face, std::size_t corner, std::size_t at,
                            std::uint64_t face_count) const {
    if (static_cast<std::int64_t>(value) < 0 || static_cast<std::uint64_t>(value) >= num_vertices_)
        [[unlikely]] {
      bad_index(static_cast<std::int64_t>(value), face, corner, at, face_count);
    }
    return static_cast<std::uint32_t>(value);
  }

  [[noreturn, gnu::cold, gnu::noinline]] void bad_index(std::int64_t value, std::uint64_t face,
                                                        std::size_t corner, std::size_t at,
                                                        std::uint64_t face_count) const {
    r_.fail_at(
        at, Kind::kIndexOutOfRange,
        "face " + of(face, face_count) + " corner " + std::to_string(corner) +
            (value < 0 ? " has negative vertex index " + std::to_string(value)
                       : " refers to vertex " + std::to_string(value) + " but there are only " +
                             std::to_string(num_vertices_) + " vertices"));
  }

  void check_degree(std::int64_t n, std::uint64_t face, std::uint64_t face_count,
                    std::size_t at) const {
    if (n < 3 || static_cast<std::uint64_t>(n) > limits_.max_face_degree) [[unlikely]] {
      bad_degree(n, face, face_count, at);
    }
  }

  [[noreturn, gnu::cold, gnu::noinline]] void bad_degree(std::int64_t n, std::uint64_t face,
                                                         std::uint64_t face_count,
                                                         std::size_t at) const {
    if (n < 3) {
      r_.fail_at(at, n < 0 ? Kind::kMalformed : Kind::kDegenerate,
                 "face " + of(face, face_count) + " has " + std::to_string(n) +
                     " vertices (a face needs at least 3)");
    }
    r_.fail_at(at, Kind::kTooLarge,
               "face " + of(face, face_count) + " has " + std::to_string(n) +
                   " vertices, above the limit of " + std::to_string(limits_.max_face_degree));
  }

  [[noreturn]] void too_many_corners(std::size_t at) const {
    r_.fail_at(at, Kind::kTooLarge, "more face corners than 32-bit offsets can address");
  }

  [[noreturn]] void degenerate(std::uint64_t face, std::uint64_t face_count, std::size_t at) const {
    r_.fail_at(at, Kind::kDegenerate,
               "face " + of(face, face_count) +
                   " has fewer than 3 distinct vertices after dropping repeated corners");
  }

  // The common layout: the face element holds only the index list, with a 1-byte count and
  // 4-byte indices. A tight loop with one bounds check per face.
  template <class C, class I>
  void faces_fast(const PlyElement& el, PolygonSoup& soup) {
    const char* const begin = r_.data();
    const char* const end = begin + r_.size();
    const char* p = r_.here();
    std::vector<std::uint32_t> ids(16);
    for (std::uint64_t f = 0; f < el.count; ++f) {
      const std::size_t at = static_cast<std::size_t>(p - begin);
      if (static_cast<std::size_t>(end - p) < sizeof(C)) truncated(el, f, at);
      const std::int64_t n = load<C, kBig>(p);
      check_degree(n, f, el.count, at);
      const std::size_t bytes = static_cast<std::size_t>(n) * sizeof(I);
      if (static_cast<std::size_t>(end - p) - sizeof(C) < bytes) truncated(el, f, at);
      p += sizeof(C);
      if (ids.size() < static_cast<std::size_t>(n)) ids.resize(static_cast<std::size_t>(n));
      for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
        ids[k] = check_index(load<I, kBig>(p + k * sizeof(I)), f, k,
                             static_cast<std::size_t>(p - begin) + k * sizeof(I), el.count);
      }
      p += bytes;
      if (!append_face(soup, ids.data(), static_cast<std::size_t>(n))) degenerate(f, el.count, at);
      if (soup.corners.size() >= kMaxCorners) [[unlikely]]
        too_many_corners(at);
    }
    r_.skip(static_cast<std::size_t>(p - r_.here()), "face data");
  }

  // Any other face layout: extra face properties, other count/index types.
  void faces_general(const PlyElement& el, int list, PolygonSoup& soup) {
    std::vector<std::uint32_t> ids(16);
    for (std::uint64_t f = 0; f < el.count; ++f) {
      const std::size_t start = r_.offset();
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& p = el.properties[k];
        const std::size_t csize = ply_type_size(p.is_list ? p.count_type : p.type);
        if (r_.remaining() < csize) truncated(el, f, start);
        if (!p.is_list) {
          r_.skip(csize, "");
          continue;
        }
        const std::size_t at = r_.offset();
        const std::int64_t n = load_as_int<kBig>(r_.here(), p.count_type);
        r_.skip(csize, "");
        if (static_cast<int>(k) != list) {
          if (n < 0)
            r_.fail_at(at, Kind::kMalformed, "negative list length in face " + of(f, el.count));
          std::uint64_t bytes = static_cast<std::uint64_t>(n) * ply_type_size(p.type);
          if (r_.remaining() < bytes) truncated(el, f, start);
          r_.skip(static_cast<std::size_t>(bytes), "");
          continue;
        }
        check_degree(n, f, el.count, at);
        const std::size_t isize = ply_type_size(p.type);
        if (r_.remaining() < static_cast<std::size_t>(n) * isize) truncated(el, f, start);
        if (ids.size() < static_cast<std::size_t>(n)) ids.resize(static_cast<std::size_t>(n));
        for (std::size_t c = 0; c < static_cast<std::size_t>(n); ++c) {
          ids[c] = check_index(load_as_int<kBig>(r_.here(), p.type), f, c, r_.offset(), el.count);
          r_.skip(isize, "");
        }
        if (!append_face(soup, ids.data(), static_cast<std::size_t>(n))) {
          degenerate(f, el.count, start);
        }
        if (soup.corners.size() >= kMaxCorners) [[unlikely]]
          too_many_corners(start);
      }
    }
  }

  void read_faces(const PlyElement& el, PolygonSoup& soup) {
    if (el.count == 0) return;
    int list = el.find("vertex_indices");
    if (list < 0) list = el.find("vertex_index");
    const PlyProperty& lp = el.properties[list];
    // Every face has at least 3 indices; the reservation never exceeds what the data can hold.
    const std::size_t min_face = el.min_binary_size() + 3 * ply_type_size(lp.type);
    const auto reserve =
        static_cast<std::size_t>(std::min(el.count, max_records(r_.remaining(), min_face)));
    reserve_large(soup.face_start, soup.face_start.size() + reserve);
    reserve_large(soup.corners, soup.corners.size() + 3 * reserve);
    if (el.properties.size() == 1 && lp.count_type == PlyType::kUint8) {
      if (lp.type == PlyType::kInt32) return faces_fast<std::uint8_t, std::int32_t>(el, soup);
      if (lp.type == PlyType::kUint32) return faces_fast<std::uint8_t, std::uint32_t>(el, soup);
    }
    faces_general(el, list, soup);
  }

  ByteReader r_;
  const ReadLimits& limits_;
  std::uint64_t num_vertices_;
};

// ---------------------------------------------------------------------------------------------
// ASCII body

class AsciiBody {
 public:
  AsciiBody(std::string_view bytes, std::string_view source, const PlyHeader& header,
            const ReadLimits& limits, std::uint64_t num_vertices)
      : sc_(bytes, source), source_(source), limits_(limits), num_vertices_(num_vertices) {
    // Walk to the data so that line numbers stay those of the file.
    while (sc_.offset() < header.data_offset && sc_.next_line()) {
    }
  }

  void read(const PlyHeader& header, PolygonSoup& soup) {
    for (const PlyElement& el : header.elements) {
      if (el.properties.empty()) continue;
      if (el.name == "vertex") {
        read_vertices(el, soup);
      } else if (el.name == "face") {
        read_faces(el, soup);
      } else {
        for (std::uint64_t i = 0; i < el.count; ++i) {
          for (const PlyProperty& p : el.properties) skip_property(el, p, i);
        }
      }
    }
  }

 private:
  // Each value takes at least one character and one separator: a bound for reservations.
  std::uint64_t fitting_records(const PlyElement& el) const {
    std::uint64_t values = (sc_.rest().size() + 1) / 2;
    return values / std::max<std::size_t>(el.properties.size(), 1);
  }

  std::string_view next(const PlyElement& el, std::uint64_t index) {
    std::string_view tok = sc_.token_any_line();
    if (tok.empty()) {
      sc_.fail(Kind::kTruncated,
               "data ends inside element '" + el.name + "' record " + of(index, el.count));
    }
    return tok;
  }

  std::int64_t list_length(const PlyElement& el, std::uint64_t index) {
    std::int64_t n = sc_.to_int(next(el, index), "list length");
    if (n < 0) {
      sc_.fail(Kind::kMalformed,
               "negative list length in element '" + el.name + "' record " + of(index, el.count));
    }
    return n;
  }

  void skip_property(const PlyElement& el, const PlyProperty& p, std::uint64_t index) {
    if (!p.is_list) {
      next(el, index);
      return;
    }
    std::int64_t n = list_length(el, index);
    for (std::int64_t k = 0; k < n; ++k) next(el, index);
  }

  void read_vertices(const PlyElement& el, PolygonSoup& soup) {
    const int ix[3] = {el.find("x"), el.find("y"), el.find("z")};
    soup.points.reserve(static_cast<std::size_t>(std::min(el.count, fitting_records(el))));
    for (std::uint64_t i = 0; i < el.count; ++i) {
      Eigen::Vector3d v(0, 0, 0);
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& p = el.properties[k];
        int axis = -1;
        for (int a = 0; a < 3; ++a) {
          if (static_cast<int>(k) == ix[a]) axis = a;
        }
        if (axis < 0) {
          skip_property(el, p, i);
          continue;
        }
        std::string_view tok = next(el, i);
        const std::string what = "vertex " + std::to_string(i) + " coordinate " + axis_name(axis);
        v[axis] = ply_type_is_float(p.type) ? sc_.to_double(tok, what)
                                            : static_cast<double>(sc_.to_int(tok, what));
      }
      soup.points.push_back(v);
    }
  }

  void read_faces(const PlyElement& el, PolygonSoup& soup) {
    int list = el.find("vertex_indices");
    if (list < 0) list = el.find("vertex_index");
    const auto reserve = static_cast<std::size_t>(std::min(el.count, fitting_records(el) / 3));
    reserve_large(soup.face_start, soup.face_start.size() + reserve);
    reserve_large(soup.corners, soup.corners.size() + 3 * reserve);
    std::vector<std::uint32_t> ids(16);
    for (std::uint64_t f = 0; f < el.count; ++f) {
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& p = el.properties[k];
        if (static_cast<int>(k) != list) {
          skip_property(el, p, f);
          continue;
        }
        const std::size_t line = sc_.line();
        std::int64_t n = sc_.to_int(next(el, f), "face vertex count");
        if (n < 3) {
          sc_.fail(n < 0 ? Kind::kMalformed : Kind::kDegenerate,
                   "face " + of(f, el.count) + " has " + std::to_string(n) +
                       " vertices (a face needs at least 3)");
        }
        if (static_cast<std::uint64_t>(n) > limits_.max_face_degree) {
          sc_.fail(Kind::kTooLarge, "face " + of(f, el.count) + " has " + std::to_string(n) +
                                        " vertices, above the limit of " +
                                        std::to_string(limits_.max_face_degree));
        }
        // Each index needs a character and a separator; refuse lengths the data cannot hold.
        if (static_cast<std::uint64_t>(n) > (sc_.rest().size() + 1) / 2) {
          sc_.fail(Kind::kTruncated, "data ends inside face " + of(f, el.count) + " (it declares " +
                                         std::to_string(n) + " vertices)");
        }
        if (ids.size() < static_cast<std::size_t>(n)) ids.resize(static_cast<std::size_t>(n));
        for (std::size_t c = 0; c < static_cast<std::size_t>(n); ++c) {
          std::int64_t id = sc_.to_int(next(el, f), "vertex index");
          if (id < 0 || static_cast<std::uint64_t>(id) >= num_vertices_) {
            sc_.fail(Kind::kIndexOutOfRange,
                     "face " + of(f, el.count) + " corner " + std::to_string(c) +
                         (id < 0 ? " has negative vertex index " : " refers to vertex ") +
                         std::to_string(id) + " but there are " + std::to_string(num_vertices_) +
                         " vertices");
          }
          ids[c] = static_cast<std::uint32_t>(id);
        }
        if (!append_face(soup, ids.data(), static_cast<std::size_t>(n))) {
          throw InputError(Kind::kDegenerate, std::string(source()), "line " + std::to_string(line),
                           "face " + of(f, el.count) +
                               " has fewer than 3 distinct vertices after dropping repeated "
                               "corners");
        }
        if (soup.corners.size() >= kMaxCorners) [[unlikely]] {
          sc_.fail(Kind::kTooLarge, "more face corners than 32-bit offsets can address");
        }
      }
    }
  }

  std::string_view source() const { return source_; }

  TextScanner sc_;
  std::string_view source_;
  const ReadLimits& limits_;
  std::uint64_t num_vertices_;
};

}  // namespace

PolygonSoup read_ply(std::string_view bytes, std::string_view source, const ReadLimits& limits) {
  if (bytes.size() > limits.max_bytes) {
    throw InputError(Kind::kTooLarge, std::string(source), "",
                     "PLY data of " + std::to_string(bytes.size()) +
                         " bytes exceeds the limit of " + std::to_string(limits.max_bytes));
  }
  const PlyHeader header = parse_ply_header(bytes, source, limits);
  std::uint64_t num_vertices = 0;
  bool have_vertices = false;
  for (const PlyElement& el : header.elements) {
    if (el.name == "vertex") {
      num_vertices = el.count;
      have_vertices = true;
    }
  }
  if (!have_vertices) {
    throw InputError(Kind::kMalformed, std::string(source), "line 1",
                     "the PLY header declares no vertex element");
  }
  // Faces store 32-bit indices; the limit normally keeps us far below that.
  if (num_vertices > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError(Kind::kTooLarge, std::string(source), "",
                     "more vertices than 32-bit indices can address");
  }

  PolygonSoup soup;
  switch (header.encoding) {
    case PlyEncoding::kAscii: {
      AsciiBody body(bytes, source, header, limits, num_vertices);
      body.read(header, soup);
      break;
    }
    case PlyEncoding::kBinaryLittleEndian: {
      BinaryBody<false> body(bytes, source, header, limits, num_vertices);
      body.read(header, soup);
      break;
    }
    case PlyEncoding::kBinaryBigEndian: {
      BinaryBody<true> body(bytes, source, header, limits, num_vertices);
      body.read(header, soup);
      break;
    }
  }
  return soup;
}

std::string write_ply(const PolygonSoup& soup, bool binary) {
  const std::size_t np = soup.num_points();
  const std::size_t nf = soup.num_faces();
  std::size_t max_degree = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    max_degree = std::max(max_degree, soup.degree(f));
    for (std::uint32_t id : soup.face(f)) {
      if (id >= np) {
        throw InputError(Kind::kIndexOutOfRange, "write_ply", "face " + std::to_string(f),
                         "vertex index " + std::to_string(id) + " >= " + std::to_string(np));
      }
    }
  }
  // Smallest count type for the largest face; int indices unless they do not fit.
  const char* count_type = max_degree <= 0xFF ? "uchar" : max_degree <= 0xFFFF ? "ushort" : "uint";
  const bool uint_index = np > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());

  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  out += "comment written by acsmesh\nelement vertex ";
  append_uint(out, np);
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_uint(out, nf);
  out += "\nproperty list ";
  out += count_type;
  out += uint_index ? " uint" : " int";
  out += " vertex_indices\nend_header\n";

  if (!binary) {
    for (const Eigen::Vector3d& p : soup.points) {
      append_xyz_line(out, p);
    }
    for (std::size_t f = 0; f < nf; ++f) append_counted_face_line(out, soup.face(f));
    return out;
  }

  const std::size_t csize = max_degree <= 0xFF ? 1 : max_degree <= 0xFFFF ? 2 : 4;
  std::size_t pos = out.size();
  out.resize(pos + 24 * np + csize * nf + 4 * soup.corners.size());
  char* w = out.data();
  for (const Eigen::Vector3d& p : soup.points) {
    for (int a = 0; a < 3; ++a, pos += 8) store_le<double>(w + pos, p[a]);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t d = soup.degree(f);
    if (csize == 1) store_le<std::uint8_t>(w + pos, static_cast<std::uint8_t>(d));
    if (csize == 2) store_le<std::uint16_t>(w + pos, static_cast<std::uint16_t>(d));
    if (csize == 4) store_le<std::uint32_t>(w + pos, static_cast<std::uint32_t>(d));
    pos += csize;
    for (std::uint32_t id : soup.face(f)) {
      store_le<std::uint32_t>(w + pos, id);  // same bits as int for ids below 2^31
      pos += 4;
    }
  }
  return out;
}

}  // namespace acsmesh::io
