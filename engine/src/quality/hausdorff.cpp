// Sampled one-sided distance between surfaces, the building block of the two-sided Hausdorff
// figure. Samples are cut into fixed chunks with their own seeds and reduced in chunk order, so
// the result does not depend on how TBB schedules them.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <span>

#include "acsmesh/quality_report.hpp"

namespace acsmesh {
namespace {

constexpr std::size_t kChunk = 2048;
constexpr std::size_t kChunksPerBlock = 16;  // 32k samples between progress calls

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from the top 53 bits (portable, unlike std::uniform_real_distribution).
double unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

struct Partial {
  double max = 0, sum = 0;
};

// The sampling itself, over `vertices` and `triangle_count` triangles whose corners
// corners_of(t) gives (three points).
template <typename CornersOf>
SampledDistance sample_distance(std::span<const Eigen::Vector3d> vertices,
                                std::size_t triangle_count, const CornersOf& corners_of,
                                const TriangleBvh& to, std::size_t samples, std::uint64_t seed,
                                const std::function<void(double)>& on_progress) {
  std::vector<double> cumulative_area;  // inclusive prefix sums
  cumulative_area.reserve(triangle_count);
  double area = 0;
  for (std::size_t t = 0; t < triangle_count; ++t) {
    const std::array<Eigen::Vector3d, 3> c = corners_of(t);
    area += 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
    cumulative_area.push_back(area);
  }
  if (!(area > 0) || !std::isfinite(area)) samples = 0;  // nowhere to put random points

  SampledDistance out;
  out.samples = samples + vertices.size();
  if (out.samples == 0) return out;
  if (to.empty()) {
    out.max = out.mean = std::numeric_limits<double>::infinity();
    return out;
  }
  const std::size_t random_chunks = (samples + kChunk - 1) / kChunk;
  const std::size_t vertex_chunks = (vertices.size() + kChunk - 1) / kChunk;
  std::vector<Partial> partial(random_chunks + vertex_chunks);
  const auto sample_chunks = [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      Partial p;
      const auto add = [&](const Eigen::Vector3d& q) {
        const double d = std::sqrt(to.closest_point(q).squared_distance);
        p.max = std::max(p.max, d);
        p.sum += d;
      };
      if (c < random_chunks) {
        std::mt19937_64 rng(splitmix64(seed ^ splitmix64(c)));
        const std::size_t n = std::min(kChunk, samples - c * kChunk);
        for (std::size_t i = 0; i < n; ++i) {
          const double target = unit(rng) * area;
          std::size_t t = std::upper_bound(cumulative_area.begin(), cumulative_area.end(), target) -
                          cumulative_area.begin();
          t = std::min(t, triangle_count - 1);
          // Uniform in the triangle: s = √r1 spreads the points evenly.
          const double s = std::sqrt(unit(rng)), r2 = unit(rng);
          const std::array<Eigen::Vector3d, 3> tri = corners_of(t);
          add((1 - s) * tri[0] + s * (1 - r2) * tri[1] + s * r2 * tri[2]);
        }
      } else {
        const std::size_t first = (c - random_chunks) * kChunk;
        const std::size_t last = std::min(vertices.size(), first + kChunk);
        for (std::size_t i = first; i < last; ++i) add(vertices[i]);
      }
      partial[c] = p;
    }
  };
  // Blocks of chunks between progress calls; the chunks' seeds, not the blocks, fix the result.
  for (std::size_t first = 0; first < partial.size(); first += kChunksPerBlock) {
    const std::size_t last = std::min(partial.size(), first + kChunksPerBlock);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, last), sample_chunks);
    if (on_progress) on_progress(static_cast<double>(last) / static_cast<double>(partial.size()));
  }
  double sum = 0;
  for (const Partial& p : partial) {
    out.max = std::max(out.max, p.max);
    sum += p.sum;
  }
  out.mean = sum / static_cast<double>(out.samples);
  return out;
}

}  // namespace

SampledDistance sampled_distance(const TriMesh& from, const TriangleBvh& to, std::size_t samples,
                                 std::uint64_t seed,
                                 const std::function<void(double)>& on_progress) {
  std::vector<Eigen::Vector3d> vertices;
  vertices.reserve(from.n_vertices());
  for (auto v : from.vertices()) vertices.push_back(to_eigen(from.point(v)));
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  triangles.reserve(from.n_faces());
  for (auto f : from.faces()) {
    std::array<Eigen::Vector3d, 3> c;
    int k = 0;
    for (auto v : from.fv_range(f)) {
      if (k < 3) c[k] = to_eigen(from.point(v));
      ++k;
    }
    triangles.push_back(c);
  }
  return sample_distance(
      vertices, triangles.size(), [&](std::size_t t) { return triangles[t]; }, to, samples, seed,
      on_progress);
}

SampledDistance sampled_distance(const TriangleBvh& from, const TriangleBvh& to,
                                 std::size_t samples, std::uint64_t seed,
                                 const std::function<void(double)>& on_progress) {
  const auto corners_of = [&](std::size_t t) {
    const std::array<std::uint32_t, 3>& i = from.triangle(t);
    return std::array<Eigen::Vector3d, 3>{from.point(i[0]), from.point(i[1]), from.point(i[2])};
  };
  return sample_distance(from.points(), from.triangle_count(), corners_of, to, samples, seed,
                         on_progress);
}

}  // namespace acsmesh
