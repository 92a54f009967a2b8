// Spatial order: renumbers the points and faces of a FlatMesh along a Z-order (Morton) curve
// when the file's face order has no locality.
//
// Why: the source thinning works within chunks of consecutive faces, and every later stage
// walks neighbourhoods (fits, patches, the remesher's rings, the Hausdorff guard's walks over
// the input). bunny_loop2 with its faces and points shuffled ran 2.4x slower than in its file's
// order (15.1 s against 6.3 s): the thinning found a nearby fit for 4 k faces instead of 832 k.
// In Z-order, chunks are compact and neighbours share cache lines.
//
// Only then: a file whose consecutive faces are mostly neighbours is left as it is, since INT's
// field depends on the order its sources come in (intersection_order.hpp), and the scrambled
// order a renumbered mesh is intersected in changes sizes by a few percent either way.
//
// The order depends on the geometry only: points by their Morton code, ties by coordinates;
// faces by the code of their centroid, ties by their renumbered corners. A surface listed in
// any order without locality is therefore prepared, and remeshed, the same.

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "mesh/morton_code.hpp"
#include "prep/prep_internal.hpp"

namespace acsmesh::prep {
namespace {

bool lexicographic_less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// The order is judged on sampled faces f: the median distance between the centroids of f and
// f + 1 against the median between f and f + n/2, which any order puts far apart. The files of
// at least 1 024 faces in ../shared/data/meshes measured 0.004 (bunny_loop2) to 0.13 (bunny),
// shuffled ones 1.00. A smaller mesh is one thinning chunk, and small enough to be cache
// resident: its order is kept.
constexpr std::size_t kMinFaces = 1024;
constexpr std::size_t kSamples = 4096;
constexpr double kMaxLocalRatio = 0.5;

Eigen::Vector3d centroid_of(const FlatMesh& mesh, std::size_t f) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::uint32_t c = mesh.face_start[f]; c < mesh.face_start[f + 1]; ++c) {
    centroid += mesh.points[mesh.corners[c]];
  }
  return centroid / static_cast<double>(mesh.face_start[f + 1] - mesh.face_start[f]);
}

double median(std::vector<double>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

bool face_order_has_locality(const FlatMesh& mesh) {
  const std::size_t nf = mesh.num_faces();
  if (nf < kMinFaces) return true;
  const std::size_t stride = std::max<std::size_t>(1, (nf - 1) / kSamples);
  std::vector<double> next, across;
  for (std::size_t f = 0; f + 1 < nf && next.size() < kSamples; f += stride) {
    const Eigen::Vector3d c = centroid_of(mesh, f);
    next.push_back((centroid_of(mesh, f + 1) - c).norm());
    across.push_back((centroid_of(mesh, (f + nf / 2) % nf) - c).norm());
  }
  return median(next) <= kMaxLocalRatio * median(across);
}

void order_spatially(FlatMesh& mesh) {
  const std::size_t np = mesh.points.size();
  const std::size_t nf = mesh.num_faces();
  if (np == 0 || nf == 0) return;
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : mesh.points) box.extend(p);
  const MortonCode morton(box);

  // Points.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(np);
  for (std::uint32_t p = 0; p < np; ++p) keys[p] = {morton(mesh.points[p]), p};
  tbb::parallel_sort(keys.begin(), keys.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return lexicographic_less(mesh.points[a.second], mesh.points[b.second]);
  });
  std::vector<std::uint32_t> new_point(np);
  {
    std::vector<Eigen::Vector3d> points(np);
    std::vector<std::uint32_t> origin(np);
    for (std::uint32_t i = 0; i < np; ++i) {
      const std::uint32_t p = keys[i].second;
      new_point[p] = i;
      points[i] = mesh.points[p];
      origin[i] = mesh.point_origin[p];
    }
    mesh.points = std::move(points);
    mesh.point_origin = std::move(origin);
  }
  std::vector<std::pair<std::uint64_t, std::uint32_t>>().swap(keys);
  for (std::uint32_t& c : mesh.corners) c = new_point[c];
  std::vector<std::uint32_t>().swap(new_point);

  // Faces, each keeping its first corner (a non-planar polygon's fan depends on it).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> face_keys(nf);
  for (std::uint32_t f = 0; f < nf; ++f) face_keys[f] = {morton(centroid_of(mesh, f)), f};
  const auto corners_of = [&](std::uint32_t f) {
    return std::pair(mesh.corners.begin() + mesh.face_start[f],
                     mesh.corners.begin() + mesh.face_start[f + 1]);
  };
  tbb::parallel_sort(face_keys.begin(), face_keys.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    const auto [ab, ae] = corners_of(a.second);
    const auto [bb, be] = corners_of(b.second);
    return std::lexicographical_compare(ab, ae, bb, be);
  });
  std::vector<std::uint32_t> corners;
  corners.reserve(mesh.corners.size());
  std::vector<std::uint32_t> face_start;
  face_start.reserve(nf + 1);
  face_start.push_back(0);
  for (const auto& key : face_keys) {
    const auto [b, e] = corners_of(key.second);
    corners.insert(corners.end(), b, e);
    face_start.push_back(static_cast<std::uint32_t>(corners.size()));
  }
  mesh.corners = std::move(corners);
  mesh.face_start = std::move(face_start);
}

}  // namespace acsmesh::prep
