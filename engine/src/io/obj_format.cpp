#include "io/obj_format.hpp"

#include <cctype>
#include <cstdint>
#include <string>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "io/soup_builder.hpp"
#include "io/text_scanner.hpp"

namespace acsmesh::io {
namespace {

using Kind = InputError::Kind;

// Tokens of one logical OBJ line: a backslash ending a physical line joins the next one (it
// acts as a separator), and a token starting with '#' begins a comment up to the line end.
class ObjLine {
 public:
  explicit ObjLine(TextScanner& sc) : sc_(sc) {}

  // Next token of the logical line; empty at its end.
  std::string_view next() {
    for (;;) {
      std::string_view tok = sc_.token();
      if (tok.empty()) return tok;
      if (tok.front() == '#') {
        sc_.rest_of_line();
        return {};
      }
      if (tok.back() == '\\' && sc_.at_line_end()) {
        tok.remove_suffix(1);
        sc_.next_line();
        if (tok.empty()) continue;
      }
      return tok;
    }
  }

  void skip_rest() {
    while (!next().empty()) {
    }
  }

 private:
  TextScanner& sc_;
};

bool is_ignored_keyword(std::string_view key) {
  // Attributes, grouping, materials, smoothing, free-form geometry: nothing a soup keeps.
  static constexpr std::string_view kIgnored[] = {
      "vt",       "vn",     "vp",     "o",          "g",         "s",      "usemtl",
      "mtllib",   "l",      "p",      "mg",         "lod",       "cstype", "deg",
      "bmat",     "step",   "curv",   "curv2",      "surf",      "parm",   "trim",
      "hole",     "scrv",   "sp",     "end",        "con",       "bevel",  "c_interp",
      "d_interp", "usemap", "maplib", "shadow_obj", "trace_obj", "ctech",  "stech"};
  for (std::string_view k : kIgnored) {
    if (key == k) return true;
  }
  return false;
}

class ObjReader {
 public:
  ObjReader(std::string_view bytes, std::string_view source, const ReadLimits& limits)
      : sc_(bytes, source),
        line_(sc_),
        source_(source),
        limits_(limits),
        max_vertices_(vertex_cap(limits.max_vertices)) {}

  PolygonSoup run() {
    do {
      last_line_ = sc_.line();
      std::string_view key = line_.next();
      if (key.empty()) continue;
      if (key == "v") {
        read_vertex();
      } else if (key == "f") {
        read_face();
      } else if (is_ignored_keyword(key) || std::isalpha(static_cast<unsigned char>(key.front()))) {
        // Unknown alphabetic keywords are extensions of other tools; skipping them is safe.
        line_.skip_rest();
      } else {
        sc_.fail(Kind::kMalformed, "unexpected '" + printable(key) + "' at the start of a line");
      }
    } while (sc_.next_line());
    finish();
    return std::move(soup_);
  }

 private:
  void read_vertex() {
    if (soup_.points.size() >= max_vertices_) {
      sc_.fail(Kind::kTooLarge, "more vertices than the limit of " + std::to_string(max_vertices_));
    }
    double x = sc_.to_double(line_.next(), "x coordinate");
    double y = sc_.to_double(line_.next(), "y coordinate");
    double z = sc_.to_double(line_.next(), "z coordinate");
    line_.skip_rest();  // optional w and per-vertex colours
    soup_.points.emplace_back(x, y, z);
  }

  void read_face() {
    if (soup_.num_faces() >= limits_.max_faces) {
      sc_.fail(Kind::kTooLarge,
               "more faces than the limit of " + std::to_string(limits_.max_faces));
    }
    const std::size_t nv = soup_.points.size();
    face_.clear();
    for (std::string_view tok = line_.next(); !tok.empty(); tok = line_.next()) {
      if (face_.size() >= limits_.max_face_degree) {
        sc_.fail(Kind::kTooLarge, "face has more corners than the limit of " +
                                      std::to_string(limits_.max_face_degree));
      }
      face_.push_back(resolve_corner(tok, nv));
    }
    if (face_.size() < 3) {
      sc_.fail(Kind::kDegenerate,
               "face has " + std::to_string(face_.size()) + " corner(s); at least 3 are needed");
    }
    std::size_t dropped = drop_consecutive_repeats(face_);
    if (face_.size() < 3 || count_distinct(face_, scratch_) < 3) {
      sc_.fail(Kind::kDegenerate, "face has fewer than 3 distinct vertices");
    }
    if (!corners_fit(soup_, face_.size())) {
      sc_.fail(Kind::kTooLarge, "more face corners than 32-bit offsets can address");
    }
    soup_.repeated_corners_dropped += dropped;
    soup_.add_face(face_);
  }

  // Parses "i", "i/t", "i//n" or "i/t/n" and returns the 0-based vertex id. Positive indices may
  // refer to vertices defined later in the file; they are checked at the end.
  std::uint32_t resolve_corner(std::string_view tok, std::size_t nv) {
    std::size_t slash = tok.find('/');
    std::int64_t idx = sc_.to_int(tok.substr(0, slash), "vertex index");
    if (slash != std::string_view::npos) check_attribute_refs(tok.substr(slash + 1));
    if (idx == 0) {
      sc_.fail(Kind::kIndexOutOfRange, "vertex index 0 is invalid (OBJ indices start at 1; " +
                                           std::to_string(nv) + " vertices defined so far)");
    }
    if (idx < 0) {
      // Relative: -1 is the latest vertex.
      if (static_cast<std::uint64_t>(-(idx + 1)) >= nv) {
        sc_.fail(Kind::kIndexOutOfRange, "relative vertex index " + std::to_string(idx) +
                                             " reaches before the first vertex (" +
                                             std::to_string(nv) + " vertices defined so far)");
      }
      return static_cast<std::uint32_t>(static_cast<std::int64_t>(nv) + idx);
    }
    if (static_cast<std::uint64_t>(idx) > max_vertices_) {
      sc_.fail(Kind::kIndexOutOfRange, "vertex index " + std::to_string(idx) +
                                           " is out of range (beyond the vertex limit of " +
                                           std::to_string(max_vertices_) + ")");
    }
    if (static_cast<std::uint64_t>(idx) > nv && idx > max_forward_index_) {
      max_forward_index_ = idx;
      max_forward_line_ = sc_.line();
    }
    return static_cast<std::uint32_t>(idx - 1);
  }

  // Texture and normal references are ignored but must still be integers (or empty).
  void check_attribute_refs(std::string_view rest) {
    std::size_t slash = rest.find('/');
    std::string_view t = rest.substr(0, slash);
    if (!t.empty()) sc_.to_int(t, "texture coordinate index");
    if (slash == std::string_view::npos) return;
    std::string_view n = rest.substr(slash + 1);
    if (n.find('/') != std::string_view::npos) {
      sc_.fail(Kind::kMalformed, "face corner has more than three '/'-separated parts");
    }
    if (!n.empty()) sc_.to_int(n, "normal index");
  }

  void finish() {
    const std::size_t nv = soup_.points.size();
    if (max_forward_index_ > 0 && static_cast<std::uint64_t>(max_forward_index_) > nv) {
      fail_at(max_forward_line_, Kind::kIndexOutOfRange,
              "vertex index " + std::to_string(max_forward_index_) +
                  " is out of range (the file has " + std::to_string(nv) + " vertices)");
    }
    // Whole-file problems name the last line (the scanner is already past its line end).
    if (soup_.num_faces() == 0) {
      if (nv == 0) fail_at(last_line_, Kind::kTruncated, "empty input: no vertices and no faces");
      fail_at(last_line_, Kind::kDegenerate, "no faces (" + std::to_string(nv) + " vertices read)");
    }
  }

  [[noreturn]] void fail_at(std::size_t line, Kind kind, const std::string& detail) const {
    throw InputError(kind, std::string(source_), "line " + std::to_string(line), detail);
  }

  static std::string printable(std::string_view tok) {
    std::string s;
    for (char c : tok.substr(0, 20)) {
      unsigned char u = static_cast<unsigned char>(c);
      if (std::isprint(u)) {
        s += c;
      } else {
        static constexpr char kHex[] = "0123456789abcdef";
        s += "\\x";
        s += kHex[u >> 4];
        s += kHex[u & 15];
      }
    }
    return tok.size() > 20 ? s + "..." : s;
  }

  TextScanner sc_;
  ObjLine line_;
  std::string_view source_;
  const ReadLimits& limits_;
  const std::size_t max_vertices_;
  PolygonSoup soup_;
  std::vector<std::uint32_t> face_;
  std::vector<std::uint32_t> scratch_;
  std::int64_t max_forward_index_ = 0;
  std::size_t max_forward_line_ = 0;
  std::size_t last_line_ = 1;
};

}  // namespace

PolygonSoup read_obj(std::string_view bytes, std::string_view source, const ReadLimits& limits) {
  return ObjReader(without_utf8_bom(bytes), source, limits).run();
}

std::string write_obj(const PolygonSoup& soup) {
  std::string out;
  out.reserve(32 + soup.num_points() * 64 + soup.corners.size() * 8 + soup.num_faces() * 3);
  out += "# acsmesh\n";
  for (const Eigen::Vector3d& p : soup.points) {
    out += "v ";
    append_xyz_line(out, p);
  }
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    out += 'f';
    for (std::uint32_t v : soup.face(f)) {
      out += ' ';
      append_uint(out, std::uint64_t{v} + 1);
    }
    out += '\n';
  }
  return out;
}

}  // namespace acsmesh::io
