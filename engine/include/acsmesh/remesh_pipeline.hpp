#pragma once
// The whole remeshing pipeline of paper §2 as one call: prepare the polygonal input, measure
// metric sources, build the adaptive control space, build the local reference surfaces and
// curves, triangulate the polygons, remesh in the control space's metric and measure the result.
// The CLI's in-process mode and the service's Remesh call both run these stages.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "acsmesh/control_space.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/polygon_soup.hpp"
#include "acsmesh/polygon_triangulation.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/quality_report.hpp"
#include "acsmesh/remesher.hpp"
#include "acsmesh/source_generation.hpp"

namespace acsmesh {

// γc used when a Hausdorff tolerance is set and γc is not: the tolerance then sets the sizes and
// γc only keeps an edge within about one curvature radius (decision 0004: at 0.5 γc, not the
// tolerance, still set the sizes of camelhead and bunny_loop2).
inline constexpr double kHausdorffModeCurvatureRatio = 1.0;
// Share of the Hausdorff tolerance that the remesher's guard and its far-input refinement aim
// for: both look at vertices and points along edges (midpoints and quarter points), while a
// triangle's centre lies farther from the surface (κh²/6 against κh²/8 for an edge) and edges
// up to √2 in the metric are kept, so aiming at the full tolerance overshoots it.
inline constexpr double kToleranceShare = 0.65;
// Share of the tolerance in the chord bound of the sizes, h ≤ √(8·share·TOL·D/κ). Larger than
// the guard's: the guard and the refinement keep the distance where the sizes alone would pass
// it (at 0.65 bunny_loop2 ended at 0.065 % D for a 0.1 % request; at 1.0 bunny at 2e-3 passed it).
inline constexpr double kChordToleranceShare = 0.8;

// Every parameter of the paper plus the Hausdorff tolerance. Lengths marked "× D" are relative
// to the bounding-box diagonal D of the prepared input.
struct PipelineParameters {
  double h_min = 1e-4;  // × D: smallest requested edge length
  double h_max = 0.5;   // × D: largest requested edge length
  // γc: edge length per curvature radius; 0 = automatic: 0.15 (the paper's), or
  // kHausdorffModeCurvatureRatio when a Hausdorff tolerance is set.
  double curvature_ratio = 0.0;
  double max_anisotropy = 2.0;  // γa: largest ratio of sizes in one metric
  double gradation = 2.0;       // β: size ratio per unit metric length
  int layers = 2;               // rings of faces around a face for its quadric fit
  double sharp_angle_degrees = 60.0;
  BuildMethod method = BuildMethod::kIntersection;
  ReuseMode reuse = ReuseMode::kFaceOnly;
  // Source thinning on inputs much finer than their sizes (SourceGenerationOptions::thinning);
  // 0 = a fit and a source for every face, as in the paper.
  double source_thinning = kDefaultSourceThinning;
  // × D; 0 = off. When set, sizes are bounded by the chord error √(8·0.8·TOL·D/κ) along each
  // principal direction and the remesher's Hausdorff guard aims at 0.65·TOL·D (see above).
  double hausdorff = 0.0;
  RemeshParameters remesh;
  bool measure_quality = true;
  QualityOptions quality;
  int threads = 0;  // 0 = every available core; the output does not depend on it

  // γc after the automatic rule.
  double effective_curvature_ratio() const;

  // Throws InputError(kInvalidParameter) naming the parameter.
  void validate() const;
};

// Stages in the order they run; names as reported in progress events and stage times.
enum class PipelineStage {
  kPrepare,
  kSources,
  kControlSpace,
  kReference,    // patch quadrics (its time includes the triangles' search structures, built after)
  kTriangulate,  // polygons split into triangles: the remesh's start mesh
  kRemesh,
  kQuality
};
const char* to_string(PipelineStage stage);

// Called with the running stage and its fraction done; returning false cancels the run, which
// then throws RemeshCancelled (acsmesh/remesher.hpp).
using PipelineProgress = std::function<bool(PipelineStage, double)>;

struct RemeshOutcome {
  RemeshResult result;
  QualityReport quality;  // empty unless measure_quality; its stage_seconds are filled always
};

// The prepared input's counts. The pipeline frees the prepared polygon mesh once the reference
// geometry is built (on bunny_loop2 ~120 MB under the remesh's memory peak); callers that need
// the mesh itself prepare it with prepare_mesh.
struct InputSummary {
  std::size_t vertices = 0, faces = 0;
  double diagonal = 0.0;
  bool spatially_reordered = false;  // PrepReport::spatially_reordered
};

struct PipelineOutput {
  InputSummary input;
  std::unique_ptr<ControlSpace> control_space;
  SourceStatistics sources;  // what the source stage measured
  RemeshOutcome outcome;
};

// The control-space stages: metric sources of prepared and the octree built from them.
struct BuiltControlSpace {
  std::unique_ptr<OctreeControlSpace> space;
  // What the source stage measured. With INT the sources are inserted as they are made, so
  // its seconds include that insertion and build_seconds is the gradation smoothing alone.
  SourceStatistics sources;
  double build_seconds = 0.0;  // the octree build incl. gradation (INT: the gradation)
};

// The control-space stages with their statistics: the sources of prepared measured with
// parameters (sizes, γc, γa, β, layers, method and reuse mode) and the octree built from them.
BuiltControlSpace build_octree_control_space(const PreparedMesh& prepared,
                                             const PipelineParameters& parameters);

std::unique_ptr<ControlSpace> build_control_space(
    const PreparedMesh& prepared, const PipelineParameters& parameters,
    std::vector<std::pair<std::string, double>>* stage_seconds = nullptr,
    SourceStatistics* sources = nullptr);

// The stages after the control space: triangulate, reference geometry, remesh, quality.
RemeshOutcome remesh_with_control_space(const PreparedMesh& prepared,
                                        const ControlSpace& control_space,
                                        const PipelineParameters& parameters,
                                        const PipelineProgress& progress = {});

// All stages from a polygon soup.
PipelineOutput run_remesh_pipeline(PolygonSoup soup, const PipelineParameters& parameters,
                                   const PipelineProgress& progress = {});

}  // namespace acsmesh
