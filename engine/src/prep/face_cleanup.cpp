// Face cleanup after welding: a face must keep ≥ 3 distinct vertices, visit no vertex twice,
// have a non-zero (Newell) area, and not repeat the vertex set of an earlier face.

#include <algorithm>
#include <span>

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {
namespace {

// Faces with area below this fraction of D² are zero-area (rounding noise is ~1e-16·D²).
constexpr double kZeroAreaRelative = 1e-14;

std::uint64_t hash_sorted(std::span<const std::uint32_t> ids) {
  std::uint64_t h = 0xcbf29ce484222325ull ^ ids.size();
  for (std::uint32_t v : ids) {
    h ^= v;
    h *= 0x100000001B3ull;
    h ^= h >> 32;
  }
  return h * 0x9E3779B97F4A7C15ull;
}

// Open addressing set of faces keyed by their sorted vertex set.
class FaceSet {
 public:
  FaceSet(const FlatMesh& mesh, std::size_t expected) : mesh_(mesh) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap <<= 1;
    slots_.assign(cap, kNone);
    hashes_.resize(cap);
    mask_ = cap - 1;
  }
  // Inserts face f (already appended to mesh) unless an equal set exists; returns true if new.
  bool insert(std::uint32_t f, std::span<const std::uint32_t> sorted) {
    const std::uint64_t h = hash_sorted(sorted);
    std::size_t i = h & mask_;
    while (slots_[i] != kNone) {
      if (hashes_[i] == h && same_set(slots_[i], sorted)) return false;
      i = (i + 1) & mask_;
    }
    slots_[i] = f;
    hashes_[i] = h;
    return true;
  }

 private:
  bool same_set(std::uint32_t g, std::span<const std::uint32_t> sorted) {
    const std::uint32_t b = mesh_.face_start[g], e = mesh_.face_start[g + 1];
    if (e - b != sorted.size()) return false;
    scratch_.assign(mesh_.corners.begin() + b, mesh_.corners.begin() + e);
    std::sort(scratch_.begin(), scratch_.end());
    return std::equal(scratch_.begin(), scratch_.end(), sorted.begin());
  }

  const FlatMesh& mesh_;
  std::vector<std::uint32_t> slots_;
  std::vector<std::uint64_t> hashes_;
  std::vector<std::uint32_t> scratch_;
  std::size_t mask_ = 0;
};

}  // namespace

FlatMesh cleanup_faces(const PolygonSoup& soup, const std::vector<std::uint32_t>& representative,
                       double diagonal, PrepReport& report) {
  FlatMesh out;
  const std::size_t nf = soup.num_faces();
  out.face_start.reserve(nf + 1);
  out.corners.reserve(soup.corners.size());
  const double min_twice_area = 2.0 * kZeroAreaRelative * diagonal * diagonal;

  FaceSet seen(out, nf);
  std::vector<std::uint32_t> face, sorted;
  for (std::size_t f = 0; f < nf; ++f) {
    face.clear();
    for (std::uint32_t v : soup.face(f)) {
      const std::uint32_t r = representative[v];
      if (face.empty() || face.back() != r) face.push_back(r);
    }
    while (face.size() > 1 && face.back() == face.front()) face.pop_back();
    report.repeated_corners_dropped += soup.degree(f) - face.size();
    sorted.assign(face.begin(), face.end());
    std::sort(sorted.begin(), sorted.end());
    // A vertex visited twice (also "< 3 distinct") cannot be one halfedge face.
    if (face.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end() ||
        newell(soup.points, face).norm() <= min_twice_area) {
      ++report.degenerate_faces_removed;
      continue;
    }
    out.corners.insert(out.corners.end(), face.begin(), face.end());
    out.face_start.push_back(static_cast<std::uint32_t>(out.corners.size()));
    if (!seen.insert(static_cast<std::uint32_t>(out.num_faces() - 1), sorted)) {
      out.corners.resize(out.face_start[out.num_faces() - 1]);
      out.face_start.pop_back();
      ++report.duplicate_faces_removed;
    }
  }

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
