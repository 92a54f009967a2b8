#include "io/stl_format.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "acsmesh/input_error.hpp"
#include "io/byte_reader.hpp"
#include "io/position_welder.hpp"
#include "io/text_scanner.hpp"

namespace acsmesh::io {

namespace {

using Kind = InputError::Kind;

constexpr std::size_t kHeaderBytes = 84;  // 80-byte free text + uint32 facet count
constexpr std::size_t kFacetBytes = 50;   // normal, 3 corners (12 floats), uint16 attribute
// face_start holds 32-bit offsets, so the corner total must stay below 2^32.
constexpr std::uint64_t kMaxCorners = std::numeric_limits<std::uint32_t>::max();

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i] >= 'A' && a[i] <= 'Z' ? static_cast<char>(a[i] - 'A' + 'a') : a[i];
    if (x != b[i]) return false;
  }
  return true;
}

// ASCII STL begins with the keyword "solid", possibly after whitespace.
bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() &&
         (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) {
    ++i;
  }
  if (bytes.size() - i < 5 || !iequals(bytes.substr(i, 5), "solid")) return false;
  return bytes.size() - i == 5 || std::isspace(static_cast<unsigned char>(bytes[i + 5]));
}

// Adds a triangle of welded ids; a facet with repeated corners is dropped and its repeated
// corners are counted, as for repeated indices in indexed formats.
void add_triangle(PolygonSoup& soup, const std::array<std::uint32_t, 3>& t) {
  const std::size_t distinct = 1 + (t[1] != t[0]) + (t[2] != t[0] && t[2] != t[1]);
  if (distinct < 3) {
    soup.repeated_corners_dropped += 3 - distinct;
    return;
  }
  soup.corners.insert(soup.corners.end(), t.begin(), t.end());
  soup.face_start.push_back(static_cast<std::uint32_t>(soup.corners.size()));
}

void check_vertex_limit(const PolygonSoup& soup, const ReadLimits& limits, std::string_view source,
                        const std::string& location) {
  if (soup.points.size() > limits.max_vertices) {
    throw InputError(Kind::kTooLarge, std::string(source), location,
                     "more than " + std::to_string(limits.max_vertices) + " distinct vertices");
  }
}

PolygonSoup read_binary(std::string_view bytes, std::string_view source, std::uint32_t n,
                        const ReadLimits& limits) {
  PolygonSoup soup;
  soup.face_start.reserve(std::size_t{n} + 1);
  soup.corners.reserve(3 * std::size_t{n});
  // A closed triangle mesh has about half as many vertices as triangles.
  PositionWelder welder(soup.points, n / 2 + 16);
  const ByteReader r(bytes, source);
  const char* data = bytes.data();
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t base = kHeaderBytes + f * kFacetBytes + 12;  // the normal is ignored
    std::array<std::uint32_t, 3> t{};
    for (std::size_t c = 0; c < 3; ++c) {
      Eigen::Vector3d p;
      for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t at = base + 12 * c + 4 * a;
        p[static_cast<Eigen::Index>(a)] = load<float, false>(data + at);
        if (!std::isfinite(p[static_cast<Eigen::Index>(a)])) {
          r.fail_at(at, Kind::kNonFinite,
                    "facet " + std::to_string(f) + " of " + std::to_string(n) + " corner " +
                        std::to_string(c) + " has a non-finite coordinate");
        }
      }
      t[c] = welder.id(p);
    }
    add_triangle(soup, t);
  }
  check_vertex_limit(soup, limits, source, "");
  return soup;
}

class AsciiStlParser {
 public:
  AsciiStlParser(std::string_view bytes, std::string_view source, const ReadLimits& limits)
      : sc_(bytes, source), source_(source), limits_(limits) {}

  PolygonSoup parse() {
    PolygonSoup soup;
    // ASCII facets take well over 100 bytes; the guess only sizes the first weld table.
    PositionWelder welder(soup.points, std::min<std::size_t>(sc_.rest().size() / 256, 1 << 20));
    bool in_solid = false;
    bool any_solid = false;
    for (std::string_view tok = sc_.token_any_line(); !tok.empty(); tok = sc_.token_any_line()) {
      if (iequals(tok, "solid")) {
        if (in_solid) sc_.fail(Kind::kMalformed, "'solid' inside a solid (missing 'endsolid')");
        sc_.rest_of_line();  // the optional name, which may contain spaces
        in_solid = any_solid = true;
      } else if (iequals(tok, "endsolid")) {
        if (!in_solid) sc_.fail(Kind::kMalformed, "'endsolid' without 'solid'");
        sc_.rest_of_line();
        in_solid = false;
      } else if (iequals(tok, "facet")) {
        if (!in_solid) sc_.fail(Kind::kMalformed, "'facet' outside a solid");
        if (facets_ >= limits_.max_faces || 3 * (facets_ + 1) > kMaxCorners) {
          sc_.fail(Kind::kTooLarge, "more than " + std::to_string(limits_.max_faces) + " facets");
        }
        std::array<std::uint32_t, 3> t{};
        read_facet(welder, t);
        check_vertex_limit(soup, limits_, source_, "line " + std::to_string(sc_.line()));
        add_triangle(soup, t);
        ++facets_;
      } else {
        sc_.fail(Kind::kMalformed, "unexpected '" + std::string(tok.substr(0, 40)) +
                                       "' (expected 'facet', 'endsolid' or 'solid')");
      }
    }
    if (!any_solid) sc_.fail(Kind::kUnknownFormat, "not an ASCII STL file (no 'solid')");
    // A missing final "endsolid" is tolerated: every facet read was complete.
    return soup;
  }

 private:
  std::string_view next(std::string_view expected_what) {
    std::string_view tok = sc_.token_any_line();
    if (tok.empty()) {
      sc_.fail(Kind::kTruncated, "ASCII STL ends inside facet " + std::to_string(facets_) +
                                     " (expected " + std::string(expected_what) + ")");
    }
    return tok;
  }

  void expect(std::string_view keyword) {
    std::string_view tok = next("'" + std::string(keyword) + "'");
    if (!iequals(tok, keyword)) {
      sc_.fail(Kind::kMalformed, "facet " + std::to_string(facets_) + ": expected '" +
                                     std::string(keyword) + "', found '" +
                                     std::string(tok.substr(0, 40)) + "'");
    }
  }

  void read_facet(PositionWelder& welder, std::array<std::uint32_t, 3>& t) {
    expect("normal");
    for (int k = 0; k < 3; ++k) next("a normal component");  // recomputed from geometry
    expect("outer");
    expect("loop");
    for (std::size_t c = 0; c < 3; ++c) {
      expect("vertex");
      Eigen::Vector3d p;
      for (Eigen::Index a = 0; a < 3; ++a) {
        const std::string what =
            "facet " + std::to_string(facets_) + " corner " + std::to_string(c) + " coordinate";
        p[a] = sc_.to_double(next("a coordinate"), what);
      }
      t[c] = welder.id(p);
    }
    expect("endloop");
    expect("endfacet");
  }

  TextScanner sc_;
  std::string_view source_;
  const ReadLimits& limits_;
  std::size_t facets_ = 0;
};

void append_double(std::string& out, double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);  // shortest round-trip form
  out.append(buf, end);
}

// Unit normal of a triangle, or zero for a degenerate one.
Eigen::Vector3d facet_normal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  Eigen::Vector3d n = (b - a).cross(c - a);
  double len = n.norm();
  return len > 0 && std::isfinite(len) ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

}  // namespace

PolygonSoup read_stl(std::string_view bytes, std::string_view source, const ReadLimits& limits) {
  if (bytes.size() > limits.max_bytes) {
    throw InputError(Kind::kTooLarge, std::string(source), "",
                     "STL data of " + std::to_string(bytes.size()) +
                         " bytes exceeds the limit of " + std::to_string(limits.max_bytes));
  }
  const bool solid = starts_with_solid(bytes);
  if (bytes.size() >= kHeaderBytes) {
    const std::uint32_t n = load<std::uint32_t, false>(bytes.data() + 80);
    const std::uint64_t expected = kHeaderBytes + std::uint64_t{kFacetBytes} * n;
    // The size rule wins over a "solid" header: many CAD exporters write "solid" into the
    // binary header. ASCII STL never holds NUL bytes, so "solid" plus NULs is a bad binary.
    const bool binary = expected == bytes.size() || !solid ||
                        std::memchr(bytes.data(), '\0', bytes.size()) != nullptr;
    if (binary) {
      if (n > limits.max_faces || 3 * std::uint64_t{n} > kMaxCorners) {
        throw InputError(Kind::kTooLarge, std::string(source), "byte 80",
                         "binary STL header declares " + std::to_string(n) +
                             " facets, above the limit of " + std::to_string(limits.max_faces));
      }
      if (expected > bytes.size()) {
        throw InputError(
            Kind::kTruncated, std::string(source), "byte " + std::to_string(bytes.size()),
            "binary STL declares " + std::to_string(n) + " facets (" + std::to_string(expected) +
                " bytes) but the data has only " + std::to_string(bytes.size()) + " bytes");
      }
      if (expected < bytes.size()) {
        throw InputError(Kind::kMalformed, std::string(source), "byte " + std::to_string(expected),
                         "binary STL declares " + std::to_string(n) + " facets (" +
                             std::to_string(expected) + " bytes) but the data has " +
                             std::to_string(bytes.size()) + " bytes");
      }
      return read_binary(bytes, source, n, limits);
    }
  }
  if (!solid) {
    throw InputError(Kind::kUnknownFormat, std::string(source), "byte 0",
                     "not an STL file: too short for binary STL (" + std::to_string(bytes.size()) +
                         " bytes < 84) and it does not begin with 'solid'");
  }
  AsciiStlParser parser(bytes, source, limits);
  return parser.parse();
}

std::string write_stl(const PolygonSoup& soup, bool binary) {
  const std::size_t np = soup.num_points();
  std::uint64_t triangles = 0;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    if (soup.degree(f) >= 3) triangles += soup.degree(f) - 2;
    for (std::uint32_t id : soup.face(f)) {
      if (id >= np) {
        throw InputError(Kind::kIndexOutOfRange, "write_stl", "face " + std::to_string(f),
                         "vertex index " + std::to_string(id) + " >= " + std::to_string(np));
      }
    }
  }
  // STL holds only triangles: each polygon becomes the fan (v0, vi, vi+1).
  auto for_each_triangle = [&soup](auto&& emit) {
    for (std::size_t f = 0; f < soup.num_faces(); ++f) {
      auto ids = soup.face(f);
      for (std::size_t i = 1; i + 1 < ids.size(); ++i) {
        emit(soup.points[ids[0]], soup.points[ids[i]], soup.points[ids[i + 1]]);
      }
    }
  };

  if (!binary) {
    std::string out = "solid acsmesh\n";
    for_each_triangle(
        [&out](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
          Eigen::Vector3d n = facet_normal(a, b, c);
          out += "facet normal ";
          for (int k = 0; k < 3; ++k) {
            append_double(out, n[k]);
            out += k < 2 ? ' ' : '\n';
          }
          out += "  outer loop\n";
          for (const Eigen::Vector3d* p : {&a, &b, &c}) {
            out += "    vertex ";
            for (int k = 0; k < 3; ++k) {
              append_double(out, (*p)[k]);
              out += k < 2 ? ' ' : '\n';
            }
          }
          out += "  endloop\nendfacet\n";
        });
    out += "endsolid acsmesh\n";
    return out;
  }

  if (triangles > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError(Kind::kTooLarge, "write_stl", "",
                     std::to_string(triangles) + " triangles do not fit a binary STL count");
  }
  std::string out(kHeaderBytes + kFacetBytes * triangles, '\0');
  std::string_view title = "acsmesh binary STL";
  std::memset(out.data(), ' ', 80);
  std::memcpy(out.data(), title.data(), title.size());
  char* w = out.data();
  store_le<std::uint32_t>(w + 80, static_cast<std::uint32_t>(triangles));
  std::size_t pos = kHeaderBytes;
  for_each_triangle(
      [w, &pos](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
        const Eigen::Vector3d n = facet_normal(a, b, c);
        for (const Eigen::Vector3d* p : {&n, &a, &b, &c}) {
          for (int k = 0; k < 3; ++k, pos += 4)
            store_le<float>(w + pos, static_cast<float>((*p)[k]));
        }
        pos += 2;  // attribute byte count stays 0
      });
  return out;
}

}  // namespace acsmesh::io
