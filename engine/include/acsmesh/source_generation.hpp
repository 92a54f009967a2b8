#pragma once
// Metric sources from a prepared mesh (paper §4.1): a quadric fitted around every face gives
// the surface curvature at the face centre (eq. 2–4), and chains of boundary or sharp edges of
// a face with an accepted fit give the contour curvature (§4.1.4). Optionally one fit serves
// neighbouring faces ("01", "012" of §4.1.3), guarded by checks that keep the metric accurate.
// On an input much finer than its sizes, mode "0" thins its sources: a fit stands for the
// nearby faces of its rings, which get none of their own.

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "acsmesh/face_neighbourhood.hpp"
#include "acsmesh/metric_from_curvature.hpp"
#include "acsmesh/metric_source.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/principal_curvatures.hpp"
#include "acsmesh/quadric_fit.hpp"

namespace acsmesh {

// Which faces one fit serves: the face only ("0"), also ring 1 ("01"), or rings 1 and 2 ("012").
enum class ReuseMode { kFaceOnly = 0, kFirstRing = 1, kTwoRings = 2 };
const char* to_string(ReuseMode mode);  // "0", "01", "012"
std::optional<ReuseMode> reuse_mode_from_string(std::string_view text);

// bunny_loop2 at --hausdorff 1e-3: 1.11 M fits -> 0.30 M, sources stage 1.57-1.60 -> 0.69 s, the
// same distance to the input; inputs about as fine as their sizes keep nearly every fit.
inline constexpr double kDefaultSourceThinning = 0.2;

struct SourceGenerationOptions {
  CurvatureSizing sizing;  // absolute lengths (CurvatureSizing::for_diagonal(D) for defaults)
  NeighbourhoodOptions neighbourhood;
  // A fit is accepted when every point lies within acceptance × (mean point distance from the
  // face centre) of the quadric (paper §4.1.1, the authors' tolerance 0.15).
  double acceptance = 0.15;
  ReuseMode reuse = ReuseMode::kFaceOnly;
  // Source thinning on inputs much finer than their sizes (mode "0" only; docs/sources.md): a
  // fit whose smaller size is at least 1/thinning times the mean distance of its points from the
  // face centre also stands for the faces of its first two rings whose normals agree with it
  // (reuse_normal_cos) and that have no feature edge (their contour sources need their fit). They
  // get no fit and no source: theirs would lie within thinning × that size of this one. A face
  // whose tolerance-scale fit (below) was kept stands for them whatever its size: its quadric
  // passes all four rings within half the chord tolerance. 0 = a fit and a source for every face
  // (the paper's "0").
  double thinning = kDefaultSourceThinning;
  // Tolerance-scale fits, with a chord tolerance only (docs/sources.md): a face whose quadric
  // over wide_fit_layers rings passes every point within wide_fit_share × the chord tolerance
  // takes its curvature from that wider fit, else from the paper's `layers` rings. bunny_loop2
  // at 1e-3: 34 154 -> 29 166 triangles at the same distance. 0 (either) = off.
  int wide_fit_layers = 4;
  double wide_fit_share = 0.5;
  // The checks a neighbour must pass to take a reused fit (see docs/sources.md).
  bool reuse_checks = true;
  double reuse_normal_cos = 0.999;  // fit normal vs the neighbour's face normal (~2.6°)
  bool contour_sources = true;
  int contour_edges_each_side = 2;
  int threads = 0;                    // 0 = every available core; the output does not depend on it
  bool keep_face_curvatures = false;  // fill GeneratedSources::face_curvatures (for evaluation)

  static SourceGenerationOptions for_diagonal(double d);
};

// Throws InputError(kInvalidParameter) naming the parameter.
void validate(const SourceGenerationOptions& options);

struct SourceStatistics {
  std::size_t faces = 0;
  std::size_t fits = 0;  // quadric fits computed
  std::size_t accepted_fits = 0;
  std::array<std::size_t, kFitRejectionCount> rejected{};  // by FitRejection (index 0 unused)
  std::size_t face_sources = 0;
  std::size_t reused = 0;         // faces served by a neighbour's fit
  std::size_t reuse_refused = 0;  // reuse offers that failed the checks
  std::size_t thinned = 0;        // faces a nearby fit stands for (no fit, no source)
  std::size_t wide_fits = 0;      // accepted fits that took the wider rings
  std::size_t contour_edges = 0;  // feature edges examined
  std::size_t contour_sources = 0;
  std::size_t contour_straight = 0;
  std::size_t contour_failed = 0;  // chain too short or no acceptable curve fit
  double seconds = 0.0;
};

struct FaceCurvature {
  bool valid = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // face centre on the fitted surface
  PrincipalCurvatures curvatures;
};

struct GeneratedSources {
  std::vector<MetricSource> sources;  // face sources in face order, then contour sources
  SourceStatistics stats;
  std::vector<FaceCurvature> face_curvatures;  // per face, when keep_face_curvatures
};

GeneratedSources generate_mesh_sources(const PreparedMesh& prepared,
                                       const SourceGenerationOptions& options);

// Receives sources in generate_mesh_sources's order, a piece at a time, one call at a time.
using SourceConsumer = std::function<void(std::span<const MetricSource>)>;

// The sources of generate_mesh_sources, in the same order, handed to `consume` piece by piece
// while later faces are still being fitted (face-only mode; the reuse modes, and
// keep_face_curvatures, generate all first and hand them over at once). The statistics'
// seconds include the time spent in `consume`.
SourceStatistics stream_mesh_sources(const PreparedMesh& prepared,
                                     const SourceGenerationOptions& options,
                                     const SourceConsumer& consume);

}  // namespace acsmesh
