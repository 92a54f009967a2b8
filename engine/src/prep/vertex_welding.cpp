// Vertex welding: points closer than the tolerance merge into the lowest-index point within the
// tolerance (no transitive chains, so the result does not depend on a merge order other than the
// input order). A hash grid with cells of twice the tolerance means a query touches ≤ 8 cells.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "acsmesh/input_error.hpp"
#include "prep/prep_internal.hpp"

namespace acsmesh::prep {
namespace {

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

std::uint64_t hash_key(const CellKey& k) {
  std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
  h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
  return h ^ (h >> 29);
}

// Open addressing map from a cell to the head of its list of representatives. A slot stores
// only the head point; its key is recomputed from that point, which keeps the table at 4
// bytes a slot (large fresh allocations cost page faults more than the recomputation).
template <typename KeyOf>
class CellTable {
 public:
  CellTable(std::size_t expected, KeyOf key_of) : key_of_(key_of) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap <<= 1;
    heads_.assign(cap, kNone);
    mask_ = cap - 1;
  }
  std::uint32_t* find_or_insert(const CellKey& k) {
    std::size_t i = hash_key(k) & mask_;
    while (heads_[i] != kNone && !(key_of_(heads_[i]) == k)) i = (i + 1) & mask_;
    return &heads_[i];
  }
  std::uint32_t find(const CellKey& k) const {
    for (std::size_t i = hash_key(k) & mask_; heads_[i] != kNone; i = (i + 1) & mask_) {
      if (key_of_(heads_[i]) == k) return heads_[i];
    }
    return kNone;
  }

 private:
  KeyOf key_of_;
  std::vector<std::uint32_t> heads_;
  std::size_t mask_ = 0;
};

std::int64_t exact_bits(double v) {
  if (v == 0.0) v = 0.0;  // -0 and +0 are the same point
  return std::bit_cast<std::int64_t>(v);
}

}  // namespace

double referenced_diagonal(const PolygonSoup& soup, const char* source) {
  const std::size_t nf = soup.num_faces();
  if (soup.face_start.empty() || soup.face_start.front() != 0 ||
      soup.face_start.back() != soup.corners.size()) {
    throw InputError(InputError::Kind::kMalformed, source, "", "face offsets do not match corners");
  }
  if (soup.points.size() >= kNone || soup.corners.size() >= kNone) {
    throw InputError(InputError::Kind::kTooLarge, source, "", "more than 2^32-1 points or corners");
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-INFINITY);
  for (std::size_t f = 0; f < nf; ++f) {
    if (soup.face_start[f + 1] < soup.face_start[f]) {
      throw InputError(InputError::Kind::kMalformed, source, "face " + std::to_string(f),
                       "face offsets decrease");
    }
    for (std::uint32_t v : soup.face(f)) {
      if (v >= soup.points.size()) {
        throw InputError(InputError::Kind::kIndexOutOfRange, source, "face " + std::to_string(f),
                         "vertex index " + std::to_string(v) +
                             " >= " + std::to_string(soup.points.size()) + " points");
      }
      const Eigen::Vector3d& p = soup.points[v];
      if (!p.allFinite()) {
        throw InputError(InputError::Kind::kNonFinite, source, "vertex " + std::to_string(v),
                         "non-finite coordinate used by face " + std::to_string(f));
      }
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  // stableNorm: the squared extent of a 1e200 or 1e-200 mesh leaves the double range.
  const double diagonal = soup.corners.empty() ? 0.0 : (hi - lo).stableNorm();
  // Finite coordinates near ±DBL_MAX can still overflow the extent (found by fuzzing: an
  // infinite diagonal made the welding tolerance infinite and its cell index NaN).
  if (!std::isfinite(diagonal)) {
    throw InputError(InputError::Kind::kNonFinite, source, "bounding box",
                     "the coordinates span more than the double range (diagonal overflows)");
  }
  // Metric tensors scale as 1/length^2 and their products as 1/length^6: a mesh of 1e100 came
  // back unadapted and one of 1e-100 lost every face to underflowing areas, while 1e±70 remesh
  // as the unit cube does. Refuse outside 1e±64 with a message that says what to do.
  if (diagonal > 0.0 && (diagonal < kMinDiagonal || diagonal > kMaxDiagonal)) {
    char detail[160];
    std::snprintf(detail, sizeof detail,
                  "the mesh spans %.3g (bounding-box diagonal), outside the supported %g..%g: "
                  "rescale the coordinates",
                  diagonal, kMinDiagonal, kMaxDiagonal);
    throw InputError(InputError::Kind::kDegenerate, source, "bounding box", detail);
  }
  return diagonal;
}

std::vector<std::uint32_t> weld_vertices(const PolygonSoup& soup, double tolerance, double diagonal,
                                         PrepReport& report) {
  const std::size_t n = soup.points.size();
  std::vector<std::uint32_t> rep(n, kNone);
  std::vector<std::uint8_t> used(n, 0);
  std::size_t num_used = 0;
  double max_abs = 0.0;
  for (std::uint32_t v : soup.corners) {
    if (!used[v]) {
      used[v] = 1;
      ++num_used;
      max_abs = std::max(max_abs, soup.points[v].cwiseAbs().maxCoeff());
    }
  }
  // Cells of at least 2·tol, so a query spans ≤ 2 cells per axis, and about the point spacing
  // of a surface (D/√n), so it usually spans one cell holding about one point. Cell
  // coordinates must stay well inside int64; tolerances that small are below double
  // resolution anyway, so merge exact duplicates only.
  const double cell =
      std::max(2.0 * tolerance, diagonal / std::sqrt(static_cast<double>(num_used) + 1.0));
  const bool exact = !(tolerance > 0.0) || max_abs / cell > 1e17;
  const double inv_cell = exact ? 0.0 : 1.0 / cell;
  const double tol2 = tolerance * tolerance;

  const auto key_of = [&](std::uint32_t i) {
    const Eigen::Vector3d& q = soup.points[i];
    if (exact) return CellKey{exact_bits(q.x()), exact_bits(q.y()), exact_bits(q.z())};
    return CellKey{static_cast<std::int64_t>(std::floor(q.x() * inv_cell)),
                   static_cast<std::int64_t>(std::floor(q.y() * inv_cell)),
                   static_cast<std::int64_t>(std::floor(q.z() * inv_cell))};
  };
  CellTable table(num_used, key_of);
  std::vector<std::uint32_t> next_in_cell(n, kNone);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    const Eigen::Vector3d& p = soup.points[i];
    std::uint32_t best = kNone;
    if (exact) {
      std::uint32_t* head = table.find_or_insert(key_of(i));
      if (*head != kNone) {
        best = *head;  // exact duplicates: the first one stays the only representative
      } else {
        *head = i;
      }
    } else {
      std::int64_t lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = static_cast<std::int64_t>(std::floor((p[a] - tolerance) * inv_cell));
        hi[a] = static_cast<std::int64_t>(std::floor((p[a] + tolerance) * inv_cell));
      }
      for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
          for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
            for (std::uint32_t r = table.find({x, y, z}); r != kNone; r = next_in_cell[r]) {
              if (r < best && (soup.points[r] - p).squaredNorm() <= tol2) best = r;
            }
          }
        }
      }
      if (best == kNone) {
        std::uint32_t* head = table.find_or_insert(key_of(i));
        next_in_cell[i] = *head;
        *head = i;
      }
    }
    if (best == kNone) {
      rep[i] = i;
    } else {
      rep[i] = best;
      ++report.vertices_merged;
    }
  }
  report.unreferenced_vertices_removed = n - num_used;  // more may follow in cleanup_faces
  return rep;
}

}  // namespace acsmesh::prep
