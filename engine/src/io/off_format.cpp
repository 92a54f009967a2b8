#include "io/off_format.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "io/soup_builder.hpp"
#include "io/text_scanner.hpp"

namespace acsmesh::io {
namespace {

using Kind = InputError::Kind;

// Smallest text a vertex ("0 0 0 ") and a face ("3 0 1 2 ") can take; caps reservations.
constexpr std::size_t kMinVertexBytes = 6;
constexpr std::size_t kMinFaceBytes = 8;

struct OffHeader {
  bool valid = false;
  bool extras = false;       // ST, C or N: per-vertex values after x y z, skipped to the line end
  bool homogeneous = false;  // 4OFF / nOFF, which we do not read
};

// Parses [ST][C][N][4][n]OFF.
OffHeader parse_header_word(std::string_view w) {
  OffHeader h;
  auto eat = [&w](std::string_view prefix) {
    if (w.substr(0, prefix.size()) != prefix) return false;
    w.remove_prefix(prefix.size());
    return true;
  };
  if (eat("ST")) h.extras = true;
  if (eat("C")) h.extras = true;
  if (eat("N")) h.extras = true;
  if (eat("4")) h.homogeneous = true;
  if (eat("n")) h.homogeneous = true;
  h.valid = (w == "OFF");
  return h;
}

class OffReader {
 public:
  OffReader(std::string_view bytes, std::string_view source, const ReadLimits& limits)
      : sc_(bytes, source), limits_(limits) {}

  PolygonSoup run() {
    std::string_view tok = next_token();
    if (tok.empty()) sc_.fail(Kind::kTruncated, "empty input: no OFF header");
    OffHeader header = parse_header_word(tok);
    if (header.valid) {
      if (header.homogeneous) {
        sc_.fail(Kind::kUnknownFormat,
                 "'" + clip(tok) + "' (homogeneous or n-dimensional OFF) is not supported");
      }
      // "OFF BINARY" announces binary data after the header line.
      if (!sc_.at_line_end()) {
        std::string_view after = sc_.rest();
        if (after.substr(0, 6) == "BINARY") {
          sc_.fail(Kind::kUnknownFormat, "binary OFF is not supported (only ASCII OFF is read)");
        }
      }
      tok = next_token();
    } else if (tok.front() < '0' || tok.front() > '9') {
      // The header keyword is optional in OFF; anything else that is not a count is not OFF.
      sc_.fail(Kind::kUnknownFormat,
               "not an OFF file: expected 'OFF' or a vertex count, found '" + clip(tok) + "'");
    }
    read_counts(tok);
    read_vertices(header.extras);
    read_faces();
    if (soup_.num_faces() == 0) {
      sc_.fail(Kind::kDegenerate,
               "no faces (" + std::to_string(soup_.num_points()) + " vertices read)");
    }
    return std::move(soup_);
  }

 private:
  // Next token anywhere after the current position, skipping '#' comments.
  std::string_view next_token() {
    for (;;) {
      std::string_view tok = sc_.token_any_line();
      if (tok.empty() || tok.front() != '#') return tok;
      sc_.rest_of_line();
    }
  }

  std::size_t read_count(std::string_view tok, const char* what) {
    if (tok.empty())
      sc_.fail(Kind::kTruncated, std::string("missing ") + what + " in the OFF header");
    std::int64_t n = sc_.to_int(tok, what);
    if (n < 0) sc_.fail(Kind::kMalformed, std::string(what) + " is negative");
    return static_cast<std::size_t>(n);
  }

  void read_counts(std::string_view first) {
    num_vertices_ = read_count(first, "vertex count");
    num_faces_ = read_count(next_token(), "face count");
    read_count(next_token(), "edge count");  // unused but part of the header
    const std::size_t max_v = vertex_cap(limits_.max_vertices);
    if (num_vertices_ > max_v) {
      sc_.fail(Kind::kTooLarge, "header declares " + std::to_string(num_vertices_) +
                                    " vertices, more than the limit of " + std::to_string(max_v));
    }
    if (num_faces_ > limits_.max_faces) {
      sc_.fail(Kind::kTooLarge, "header declares " + std::to_string(num_faces_) +
                                    " faces, more than the limit of " +
                                    std::to_string(limits_.max_faces));
    }
    // Reserve no more than the remaining bytes could hold: a lying header then fails as
    // truncated at the first missing vertex instead of allocating for the declared count.
    const std::size_t left = sc_.rest().size() + 1;  // the last token may lack a separator
    soup_.points.reserve(std::min(num_vertices_, left / kMinVertexBytes));
    soup_.face_start.reserve(std::min(num_faces_, left / kMinFaceBytes) + 1);
    soup_.corners.reserve(std::min(3 * num_faces_, left / 2));
  }

  // Plain OFF is a token stream (a vertex may span lines or share one); with ST/C/N extras the
  // rest of the vertex line is skipped, because colour counts vary between writers (3 or 4).
  void read_vertices(bool extras) {
    for (std::size_t i = 0; i < num_vertices_; ++i) {
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        std::string_view tok = next_token();
        if (tok.empty()) {
          sc_.fail(Kind::kTruncated, "vertex " + std::to_string(i) + " of " +
                                         std::to_string(num_vertices_) + " is missing");
        }
        static constexpr const char* kAxis[] = {"x", "y", "z"};
        xyz[k] = sc_.to_double(
            tok, std::string(kAxis[k]) + " coordinate of vertex " + std::to_string(i));
      }
      if (extras) sc_.rest_of_line();
      soup_.points.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  }

  // Each face: its degree, then that many indices (possibly over several lines), then anything
  // else on the line of the last index (per-face colour) is ignored.
  void read_faces() {
    const std::size_t nv = soup_.points.size();
    for (std::size_t f = 0; f < num_faces_; ++f) {
      std::string_view tok = next_token();
      if (tok.empty()) {
        sc_.fail(Kind::kTruncated,
                 "face " + std::to_string(f) + " of " + std::to_string(num_faces_) + " is missing");
      }
      std::int64_t degree = face_degree(tok, f);
      face_.clear();
      for (std::int64_t k = 0; k < degree; ++k) {
        std::string_view idx_tok = next_token();
        if (idx_tok.empty()) {
          sc_.fail(Kind::kTruncated, "face " + std::to_string(f) + " ends after " +
                                         std::to_string(k) + " of its " + std::to_string(degree) +
                                         " vertex indices");
        }
        std::int64_t idx = sc_.to_int(idx_tok, "vertex index");
        if (idx < 0 || static_cast<std::uint64_t>(idx) >= nv) {
          sc_.fail(Kind::kIndexOutOfRange,
                   "face " + std::to_string(f) + ": vertex index " + std::to_string(idx) +
                       " is out of range (the file has " + std::to_string(nv) +
                       " vertices, indices start at 0)");
        }
        face_.push_back(static_cast<std::uint32_t>(idx));
      }
      sc_.rest_of_line();
      std::size_t dropped = drop_consecutive_repeats(face_);
      if (face_.size() < 3 || count_distinct(face_, scratch_) < 3) {
        sc_.fail(Kind::kDegenerate,
                 "face " + std::to_string(f) + " has fewer than 3 distinct vertices");
      }
      if (!corners_fit(soup_, face_.size())) {
        sc_.fail(Kind::kTooLarge, "more face corners than 32-bit offsets can address");
      }
      soup_.repeated_corners_dropped += dropped;
      soup_.add_face(face_);
    }
  }

  std::int64_t face_degree(std::string_view tok, std::size_t f) {
    std::int64_t degree = 0;
    try {
      degree = sc_.to_int(tok, "face degree");
    } catch (const InputError& e) {
      // Usually a vertex line with more values than the header announces.
      if (e.kind() != Kind::kMalformed) throw;
      sc_.fail(Kind::kMalformed, e.detail() + " for face " + std::to_string(f) +
                                     " (do vertex lines carry colours or normals? then the "
                                     "header must say COFF or NOFF)");
    }
    if (degree < 3) {
      sc_.fail(Kind::kDegenerate, "face " + std::to_string(f) + " has degree " +
                                      std::to_string(degree) + "; at least 3 is needed");
    }
    if (static_cast<std::uint64_t>(degree) > limits_.max_face_degree) {
      sc_.fail(Kind::kTooLarge, "face " + std::to_string(f) + " has degree " +
                                    std::to_string(degree) + ", more than the limit of " +
                                    std::to_string(limits_.max_face_degree));
    }
    return degree;
  }

  static std::string clip(std::string_view tok) {
    std::string s(tok.substr(0, 20));
    for (char& c : s) {
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    }
    return tok.size() > 20 ? s + "..." : s;
  }

  TextScanner sc_;
  const ReadLimits& limits_;
  PolygonSoup soup_;
  std::size_t num_vertices_ = 0;
  std::size_t num_faces_ = 0;
  std::vector<std::uint32_t> face_;
  std::vector<std::uint32_t> scratch_;
};

}  // namespace

bool is_off_header_word(std::string_view word) {
  OffHeader h = parse_header_word(word);
  return h.valid;
}

PolygonSoup read_off(std::string_view bytes, std::string_view source, const ReadLimits& limits) {
  return OffReader(without_utf8_bom(bytes), source, limits).run();
}

std::string write_off(const PolygonSoup& soup) {
  std::string out;
  out.reserve(32 + soup.num_points() * 64 + soup.corners.size() * 8 + soup.num_faces() * 4);
  out += "OFF\n";
  append_uint(out, soup.num_points());
  out += ' ';
  append_uint(out, soup.num_faces());
  out += " 0\n";
  for (const Eigen::Vector3d& p : soup.points) {
    append_xyz_line(out, p);
  }
  for (std::size_t f = 0; f < soup.num_faces(); ++f) append_counted_face_line(out, soup.face(f));
  return out;
}

}  // namespace acsmesh::io
