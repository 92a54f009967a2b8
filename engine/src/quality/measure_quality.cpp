// measure_quality: the whole report from its pieces (one file per figure in this folder).

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "acsmesh/quality_report.hpp"
#include "acsmesh/triangle_bvh.hpp"
#include "acsmesh/triangle_quality.hpp"

namespace acsmesh {
namespace {

std::array<Eigen::Vector3d, 3> face_corners(const TriMesh& mesh, OpenMesh::FaceHandle f) {
  std::array<Eigen::Vector3d, 3> c;
  int k = 0;
  for (auto v : mesh.fv_range(f)) {
    if (k < 3) c[k] = to_eigen(mesh.point(v));
    ++k;
  }
  return c;
}

void fill_topology(const TriMesh& mesh, QualityReport& r) {
  for (auto v : mesh.vertices()) {
    (void)v;
    ++r.vertices;
  }
  bool manifold = true;
  for (auto v : mesh.vertices()) {
    if (mesh.is_isolated(v) || !mesh.is_manifold(v)) manifold = false;
  }
  for (auto e : mesh.edges()) {
    ++r.edges;
    r.boundary_edges += mesh.is_boundary(e);
  }
  for (auto f : mesh.faces()) {
    ++r.triangles;
    const auto c = face_corners(mesh, f);
    r.degenerate_triangles += alpha_quality(c[0], c[1], c[2]) < QualityReport::kDegenerateAlpha;
  }
  r.closed_manifold = manifold && r.boundary_edges == 0 && r.triangles > 0;
}

// Result triangles whose normal points against the input triangle nearest to their centroid:
// against its own normal and against the area-weighted normals of its corners. The second test
// keeps a folded input sliver (a facet turned against all its neighbours; camelhead has some)
// from counting the result triangles that follow the surface around it. An integer sum: the
// same for any split of the work.
std::size_t count_inverted(const TriMesh& result, const TriangleBvh& input) {
  std::vector<std::array<Eigen::Vector3d, 3>> corners;
  corners.reserve(result.n_faces());
  for (auto f : result.faces()) corners.push_back(face_corners(result, f));
  if (input.empty()) return 0;
  auto facet_normal = [&](const std::array<std::uint32_t, 3>& t) -> Eigen::Vector3d {
    const Eigen::Vector3d a = input.point(t[0]);
    return (input.point(t[1]) - a).cross(input.point(t[2]) - a);
  };
  std::vector<Eigen::Vector3d> vertex_normal(input.point_count(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < input.triangle_count(); ++i) {
    const auto& t = input.triangle(i);
    const Eigen::Vector3d n = facet_normal(t);
    for (std::uint32_t v : t) vertex_normal[v] += n;
  }
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, corners.size(), 1024), std::size_t{0},
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t n) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const auto& c = corners[i];
          const Eigen::Vector3d normal = (c[1] - c[0]).cross(c[2] - c[0]);
          const SurfacePoint sp = input.closest_point((c[0] + c[1] + c[2]) / 3.0);
          const auto& t = input.triangle(sp.triangle);
          const Eigen::Vector3d around =
              vertex_normal[t[0]] + vertex_normal[t[1]] + vertex_normal[t[2]];
          n += normal.dot(facet_normal(t)) < 0 && normal.dot(around) < 0;
        }
        return n;
      },
      std::plus<>());
}

// Samples the input (all its vertices and random points) against the result's BVH.
using InputSampler = std::function<SampledDistance(
    const TriangleBvh& result_bvh, std::uint64_t seed, const std::function<void(double)>&)>;

// The report against an input given as its BVH, its box and its sampler.
QualityReport measure_against(const TriMesh& result, const TriangleBvh& input_bvh,
                              const Eigen::AlignedBox3d& box, const InputSampler& sample_input,
                              const ControlSpace* control_space, const QualityOptions& options) {
  QualityReport r;
  fill_topology(result, r);

  r.inverted_triangles = count_inverted(result, input_bvh);

  if (control_space) {
    r.has_metric = true;
    const std::vector<double> lengths = metric_edge_lengths(result, *control_space);
    if (!lengths.empty()) {
      const auto [lo, hi] = std::minmax_element(lengths.begin(), lengths.end());
      r.metric_length_min = *lo;
      r.metric_length_max = *hi;
      r.metric_length_mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) /
                             static_cast<double>(lengths.size());
      const double low = std::sqrt(0.5), high = std::sqrt(2.0);
      const auto in_range = std::count_if(lengths.begin(), lengths.end(),
                                          [&](double l) { return l >= low && l <= high; });
      r.metric_length_share_in_range =
          static_cast<double>(in_range) / static_cast<double>(lengths.size());
    }
    r.metric_length_histogram = make_histogram(metric_length_histogram_edges(), lengths);
  }

  const std::vector<double> alpha = face_alpha_qualities(result, control_space);
  if (!alpha.empty()) {
    r.alpha_min = *std::min_element(alpha.begin(), alpha.end());
    r.alpha_mean =
        std::accumulate(alpha.begin(), alpha.end(), 0.0) / static_cast<double>(alpha.size());
  }
  r.alpha_histogram = make_histogram(alpha_histogram_edges(), alpha);

  const AngleStatistics angles = angle_statistics(result);
  r.min_angle_degrees = angles.min_degrees;
  r.share_angles_below_30 = angles.share_below_30;

  r.diagonal = box.isEmpty() ? 0.0 : box.diagonal().norm();
  const double scale = r.diagonal > 0 ? 1.0 / r.diagonal : 1.0;
  const TriangleBvh result_bvh(result);
  // Different streams for the two directions, both fixed by the seed.
  // Progress: the forward half, then the backward half.
  const auto half = [&](double offset) -> std::function<void(double)> {
    if (!options.on_progress) return {};
    return [&options, offset](double f) { options.on_progress(offset + 0.5 * f); };
  };
  const SampledDistance forward =
      sampled_distance(result, input_bvh, options.hausdorff_samples, options.seed, half(0.0));
  const SampledDistance backward =
      sample_input(result_bvh, options.seed ^ 0x5bd1e9955bd1e995ULL, half(0.5));
  r.hausdorff_forward = forward.max * scale;
  r.hausdorff_backward = backward.max * scale;
  r.hausdorff = std::max(r.hausdorff_forward, r.hausdorff_backward);
  r.mean_distance_forward = forward.mean * scale;
  r.mean_distance_backward = backward.mean * scale;
  r.samples_forward = forward.samples;
  r.samples_backward = backward.samples;
  return r;
}

}  // namespace

QualityReport measure_quality(const TriMesh& result, const TriMesh& input,
                              const ControlSpace* control_space, const QualityOptions& options) {
  const auto sample_input = [&](const TriangleBvh& to, std::uint64_t seed,
                                const std::function<void(double)>& progress) {
    return sampled_distance(input, to, options.hausdorff_samples, seed, progress);
  };
  return measure_against(result, TriangleBvh(input), bounding_box(input), sample_input,
                         control_space, options);
}

QualityReport measure_quality(const TriMesh& result, const TriangleBvh& input,
                              const ControlSpace* control_space, const QualityOptions& options) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : input.points()) box.extend(p);
  const auto sample_input = [&](const TriangleBvh& to, std::uint64_t seed,
                                const std::function<void(double)>& progress) {
    return sampled_distance(input, to, options.hausdorff_samples, seed, progress);
  };
  return measure_against(result, input, box, sample_input, control_space, options);
}

}  // namespace acsmesh
