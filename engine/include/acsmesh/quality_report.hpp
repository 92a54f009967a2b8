#pragma once
// Quality report of a remeshed surface (issue 5): counts and validity, metric edge lengths and
// metric quality α against the control space, Euclidean angles, two-sided sampled Hausdorff
// distance to the input, features kept and stage times. Keys documented in docs/quality.md.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "acsmesh/control_space.hpp"
#include "acsmesh/mesh_types.hpp"
#include "acsmesh/triangle_bvh.hpp"

namespace acsmesh {

struct QualityOptions {
  std::size_t hausdorff_samples = 100000;  // random area-weighted points per direction
  std::uint64_t seed = 1;                  // the same seed gives the same figures
  // Called on the calling thread with the share of the distance sampling done (0..1), between
  // blocks of samples; it may throw to abandon the measurement (the pipeline's cancellation:
  // under a sanitizer the sampling of a small mesh takes seconds).
  std::function<void(double)> on_progress;
};

// counts[i] holds values in [edges[i], edges[i+1]); the last count everything >= edges.back()
// (so counts.size() == edges.size()).
struct Histogram {
  std::vector<double> edges;
  std::vector<std::size_t> counts;
};

struct QualityReport {
  // Topology of the result.
  std::size_t vertices = 0, triangles = 0, edges = 0, boundary_edges = 0;
  bool closed_manifold = false;          // no boundary edge, no isolated or non-manifold vertex
  std::size_t degenerate_triangles = 0;  // Euclidean α below kDegenerateAlpha
  std::size_t inverted_triangles = 0;    // normal opposed to the nearest input triangle's normal

  // Metric edge lengths (only when a control space was given).
  bool has_metric = false;
  double metric_length_min = 0, metric_length_mean = 0, metric_length_max = 0;
  Histogram metric_length_histogram;
  double metric_length_share_in_range = 0;  // share of edges with length in [1/√2, √2]

  // α = 4√3·A/Σℓ², in the metric at each triangle's centroid (Euclidean without a control space).
  double alpha_min = 0, alpha_mean = 0;
  Histogram alpha_histogram;

  // Euclidean angles.
  double min_angle_degrees = 0;
  double share_angles_below_30 = 0;  // of all 3·triangles angles

  // Hausdorff distances relative to the input's bounding-box diagonal D (forward: from the
  // result to the input; backward: from the input to the result). Infinite when a side has no
  // triangle.
  double diagonal = 0;  // D, absolute
  double hausdorff_forward = 0, hausdorff_backward = 0, hausdorff = 0;
  double mean_distance_forward = 0, mean_distance_backward = 0;
  std::size_t samples_forward = 0, samples_backward = 0;  // random points + vertices
  // The Hausdorff tolerance asked for (`--hausdorff`, relative to D; 0: none; filled by the
  // caller), and whether the sampled distance kept within it.
  double hausdorff_requested = 0;
  bool hausdorff_within_requested() const { return hausdorff <= hausdorff_requested; }

  // Features (filled by the caller).
  std::size_t sharp_edges_input = 0, sharp_edges_output_kept = 0;
  std::size_t corners_input = 0, corners_kept = 0;

  // Wall time per pipeline stage (filled by the caller), in order.
  std::vector<std::pair<std::string, double>> stage_seconds;

  static constexpr double kDegenerateAlpha = 1e-6;
};

// Measures result against the input it was made from; control_space may be null (metric
// figures are then skipped). Deterministic for a given seed, whatever the thread count.
QualityReport measure_quality(const TriMesh& result, const TriMesh& input,
                              const ControlSpace* control_space,
                              const QualityOptions& options = {});
// The same with the input's triangles already in a BVH (the reference geometry's): the
// figures are those of measuring against the TriMesh those triangles came from.
QualityReport measure_quality(const TriMesh& result, const TriangleBvh& input,
                              const ControlSpace* control_space,
                              const QualityOptions& options = {});

// The report as a JSON object (keys in docs/quality.md).
std::string to_json(const QualityReport& report, int indent = 2);

// A short human summary, one line per figure.
std::string to_text(const QualityReport& report);

// ---- the pieces, for callers that need one figure (engine/src/quality/*.cpp) ----------------

// Fixed bucket bounds of the metric edge length histogram (0 .. 4, with 1/√2 and √2 as bounds).
std::vector<double> metric_length_histogram_edges();
// Fixed bucket bounds of the α histogram (0, 0.1, ..., 0.9).
std::vector<double> alpha_histogram_edges();
// A histogram of values over the given bounds (values below edges[0] go to the first bucket).
Histogram make_histogram(std::vector<double> edges, const std::vector<double>& values);

// Metric length of every non-deleted edge (edge_length_linear of the end points' metrics),
// indexed like mesh.edges().
std::vector<double> metric_edge_lengths(const TriMesh& mesh, const ControlSpace& control_space);

// α of every non-deleted face, in the metric at its centroid, or Euclidean when
// control_space is null; indexed like mesh.faces().
std::vector<double> face_alpha_qualities(const TriMesh& mesh, const ControlSpace* control_space);

// Euclidean angle figures of every non-deleted face.
struct AngleStatistics {
  double min_degrees = 0;
  double share_below_30 = 0;  // of all face angles
};
AngleStatistics angle_statistics(const TriMesh& mesh);

// One-sided distance from a surface to another, sampled.
struct SampledDistance {
  double max = 0, mean = 0;  // absolute
  std::size_t samples = 0;
};
// From `from` (samples random area-weighted points and all its vertices) to the exact
// closest points of `to`; deterministic per seed and independent of the thread count.
// on_progress (if set) gets the share done after each block of samples, on the calling thread.
SampledDistance sampled_distance(const TriMesh& from, const TriangleBvh& to, std::size_t samples,
                                 std::uint64_t seed,
                                 const std::function<void(double)>& on_progress = {});
// The same from the triangles of a BVH (from.points() and its triangles, in their order).
SampledDistance sampled_distance(const TriangleBvh& from, const TriangleBvh& to,
                                 std::size_t samples, std::uint64_t seed,
                                 const std::function<void(double)>& on_progress = {});

}  // namespace acsmesh
