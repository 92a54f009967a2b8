#pragma once
// Helpers shared by the text readers: face cleaning (consecutive repeats dropped, distinct
// corners counted), limit-checked growth of a PolygonSoup, and shortest round-trip number output.

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::io {

// Drops consecutive repeated corners in place (cyclically: the last corner equal to the first
// counts as a repeat) and returns how many were dropped.
inline std::size_t drop_consecutive_repeats(std::vector<std::uint32_t>& face) {
  std::size_t before = face.size();
  auto last = std::unique(face.begin(), face.end());
  face.erase(last, face.end());
  while (face.size() > 1 && face.back() == face.front()) face.pop_back();
  return before - face.size();
}

// Number of distinct vertex ids in a face (faces are short: at most max_face_degree corners).
inline std::size_t count_distinct(const std::vector<std::uint32_t>& face,
                                  std::vector<std::uint32_t>& scratch) {
  scratch.assign(face.begin(), face.end());
  std::sort(scratch.begin(), scratch.end());
  return static_cast<std::size_t>(std::unique(scratch.begin(), scratch.end()) - scratch.begin());
}

// Largest vertex count a soup can index (its ids are 32-bit), further capped by a limit.
inline std::size_t vertex_cap(std::size_t limit) {
  return std::min<std::size_t>(limit, std::numeric_limits<std::uint32_t>::max());
}

// True when `extra` more corners still fit the soup's 32-bit face offsets.
inline bool corners_fit(const PolygonSoup& soup, std::size_t extra) {
  return soup.corners.size() + extra <= std::numeric_limits<std::uint32_t>::max();
}

// Text without a leading UTF-8 byte order mark (some Windows tools write one).
inline std::string_view without_utf8_bom(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

// Appends the shortest decimal text that parses back to exactly `v` (std::to_chars).
inline void append_double(std::string& out, double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, res.ptr);
}

inline void append_uint(std::string& out, std::uint64_t v) {
  char buf[24];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, res.ptr);
}

// Appends "x y z\n" with exact round-trip digits (OBJ writes its "v " before it).
inline void append_xyz_line(std::string& out, const Eigen::Vector3d& p) {
  append_double(out, p.x());
  out += ' ';
  append_double(out, p.y());
  out += ' ';
  append_double(out, p.z());
  out += '\n';
}

// Appends "n i0 i1 ... \n", the face line of OFF and ASCII PLY.
inline void append_counted_face_line(std::string& out, std::span<const std::uint32_t> face) {
  append_uint(out, face.size());
  for (std::uint32_t v : face) {
    out += ' ';
    append_uint(out, v);
  }
  out += '\n';
}

}  // namespace acsmesh::io
