// Face cleanup after welding: a face must keep ≥ 3 distinct vertices, visit no vertex twice,
// have a non-zero (Newell) area, and not repeat the vertex set of an earlier face.

#include <algorithm>
#include <span>

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {
namespace {

// Faces with area below this fraction of D² are zero-area (rounding noise is ~1e-16·D²).
constexpr double kZeroAreaRelative = 1e-14;

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}

// Order-independent hash of a vertex set: no sorting per face.
std::uint64_t set_hash(std::span<const std::uint32_t> ids) {
  std::uint64_t h = ids.size();
  for (std::uint32_t v : ids) h += mix(v + 1);
  return h;
}

bool has_repeat(std::span<const std::uint32_t> ids, std::vector<std::uint32_t>& scratch) {
  const std::size_t k = ids.size();
  if (k <= 8) {
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i + 1; j < k; ++j) {
        if (ids[i] == ids[j]) return true;
      }
    }
    return false;
  }
  scratch.assign(ids.begin(), ids.end());
  std::sort(scratch.begin(), scratch.end());
  return std::adjacent_find(scratch.begin(), scratch.end()) != scratch.end();
}

std::span<const std::uint32_t> face_of(const FlatMesh& m, std::size_t f) {
  return {m.corners.data() + m.face_start[f], m.face_start[f + 1] - m.face_start[f]};
}

bool same_set(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b,
              std::vector<std::uint32_t>& sa, std::vector<std::uint32_t>& sb) {
  if (a.size() != b.size()) return false;
  sa.assign(a.begin(), a.end());
  sb.assign(b.begin(), b.end());
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  return sa == sb;
}

// Marks faces whose vertex set equals an earlier face's. Equal sets share their smallest
// vertex, so faces are bucketed by it (counting sort) and compared within a bucket only.
std::vector<std::uint8_t> find_duplicates(const FlatMesh& m, std::size_t num_points) {
  const std::size_t nf = m.num_faces();
  std::vector<std::uint32_t> low(nf);
  std::vector<std::uint64_t> hash(nf);
  std::vector<std::uint32_t> start(num_points + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto ids = face_of(m, f);
    low[f] = *std::min_element(ids.begin(), ids.end());
    hash[f] = set_hash(ids);
    ++start[low[f] + 1];
  }
  for (std::size_t v = 0; v < num_points; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> order(nf), fill(start.begin(), start.end() - 1);
  for (std::uint32_t f = 0; f < nf; ++f) order[fill[low[f]]++] = f;  // ascending within

  std::vector<std::uint8_t> dup(nf, 0);
  std::vector<std::uint32_t> sa, sb;
  for (std::size_t v = 0; v < num_points; ++v) {
    for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const std::uint32_t f = order[i];
      if (dup[f]) continue;
      for (std::uint32_t j = i + 1; j < start[v + 1]; ++j) {
        const std::uint32_t g = order[j];
        if (!dup[g] && hash[g] == hash[f] && same_set(face_of(m, f), face_of(m, g), sa, sb)) {
          dup[g] = 1;
        }
      }
    }
  }
  return dup;
}

}  // namespace

FlatMesh cleanup_faces(const PolygonSoup& soup, const std::vector<std::uint32_t>& representative,
                       double diagonal, PrepReport& report) {
  FlatMesh out;
  const std::size_t nf = soup.num_faces();
  out.face_start.reserve(nf + 1);
  out.corners.reserve(soup.corners.size());
  const double min_twice_area = 2.0 * kZeroAreaRelative * diagonal * diagonal;

  std::vector<std::uint32_t> scratch;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t b = out.corners.size();
    for (std::uint32_t v : soup.face(f)) {
      const std::uint32_t r = representative[v];
      if (out.corners.size() == b || out.corners.back() != r) out.corners.push_back(r);
    }
    while (out.corners.size() > b + 1 && out.corners.back() == out.corners[b]) {
      out.corners.pop_back();
    }
    const std::span<const std::uint32_t> face(out.corners.data() + b, out.corners.size() - b);
    report.repeated_corners_dropped += soup.degree(f) - face.size();
    // A vertex visited twice (also "< 3 distinct") cannot be one halfedge face.
    if (face.size() < 3 || has_repeat(face, scratch) ||
        newell(soup.points, face).norm() <= min_twice_area) {
      ++report.degenerate_faces_removed;
      out.corners.resize(b);
      continue;
    }
    out.face_start.push_back(static_cast<std::uint32_t>(out.corners.size()));
  }

  // Drop duplicates in place, keeping the first face of each vertex set.
  const std::vector<std::uint8_t> dup = find_duplicates(out, soup.points.size());
  std::size_t write = 0, kept = 0;
  for (std::size_t f = 0; f < out.num_faces(); ++f) {
    const std::uint32_t b = out.face_start[f], e = out.face_start[f + 1];
    if (dup[f]) {
      ++report.duplicate_faces_removed;
      continue;
    }
    for (std::uint32_t c = b; c < e; ++c) out.corners[write++] = out.corners[c];
    out.face_start[++kept] = static_cast<std::uint32_t>(write);
  }
  out.corners.resize(write);
  out.face_start.resize(kept + 1);

  // Compact the points to those the kept faces use, in input order.
  std::vector<std::uint32_t> new_index(soup.points.size(), kNone);
  for (std::uint32_t v : out.corners) new_index[v] = 0;
  std::size_t merged_or_unused = 0;
  for (std::uint32_t v = 0; v < soup.points.size(); ++v) {
    if (new_index[v] == kNone) {
      ++merged_or_unused;
      continue;
    }
    new_index[v] = static_cast<std::uint32_t>(out.points.size());
    out.points.push_back(soup.points[v]);
    out.point_origin.push_back(v);
  }
  for (std::uint32_t& v : out.corners) v = new_index[v];
  // Points neither merged nor kept were unreferenced (from the start or after cleanup).
  report.unreferenced_vertices_removed = merged_or_unused - report.vertices_merged;
  return out;
}

}  // namespace acsmesh::prep
