#include "acsmesh/remesh_pipeline.hpp"

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <set>
#include <string>

#include "acsmesh/input_error.hpp"
#include "acsmesh/intersection_order.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/reference_geometry.hpp"
#include "mesh/free_heap_pages.hpp"

namespace acsmesh {

namespace {

using Clock = std::chrono::steady_clock;
using StageTimes = std::vector<std::pair<std::string, double>>;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void bad_parameter(const char* name, const std::string& why) {
  throw InputError(InputError::Kind::kInvalidParameter, "remesh parameters", name, why);
}

bool finite_in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

// Reports stage progress and turns a "stop" answer into RemeshCancelled.
class StageReporter {
 public:
  explicit StageReporter(const PipelineProgress& progress) : progress_(progress) {}
  void report(PipelineStage stage, double fraction) const {
    if (progress_ && !progress_(stage, fraction)) throw RemeshCancelled();
  }

 private:
  const PipelineProgress& progress_;
};

// Limits TBB's workers for the duration of a run when the caller asked for a thread count.
std::optional<tbb::global_control> thread_limit(int threads) {
  if (threads <= 0) return std::nullopt;
  return std::optional<tbb::global_control>(std::in_place,
                                            tbb::global_control::max_allowed_parallelism,
                                            static_cast<std::size_t>(threads));
}

// What the quality report's feature counts need of the input: its feature edges and the
// places of its corners.
struct InputFeatures {
  std::size_t sharp_edges = 0;
  std::vector<std::array<double, 3>> corners;  // one entry per corner vertex
};

std::array<double, 3> point_key(const OpenMesh::Vec3d& p) {
  return {p[0], p[1], p[2]};
}

InputFeatures input_features(const PreparedMesh& prepared) {
  InputFeatures f;
  for (auto e : prepared.mesh.edges()) f.sharp_edges += prepared.is_feature_edge(e);
  for (auto v : prepared.mesh.vertices()) {
    if (prepared.is_corner(v)) f.corners.push_back(point_key(prepared.mesh.point(v)));
  }
  return f;
}

// Feature counts of the quality report: input feature edges and corners, output feature edges,
// and the input corners found at exactly the same place among the output's corners.
void count_features(const InputFeatures& input, const RemeshResult& result, QualityReport& report) {
  std::set<std::array<double, 3>> output_corners;
  for (auto v : result.mesh.vertices()) {
    if (result.vertex_flags[v.idx()] & kVertexCorner)
      output_corners.insert(point_key(result.mesh.point(v)));
  }
  report.sharp_edges_input = input.sharp_edges;
  report.sharp_edges_output_kept = 0;
  for (std::uint8_t f : result.edge_flags) {
    report.sharp_edges_output_kept += (f & (kEdgeBoundary | kEdgeSharp)) != 0;
  }
  report.corners_input = input.corners.size();
  report.corners_kept = 0;
  for (const auto& c : input.corners) report.corners_kept += output_corners.count(c);
}

// What the stages after the control space may release of a prepared mesh they do not own:
// its face normals once the reference patches are fitted (nothing reads them after), and the
// whole mesh once it is triangulated. The pipeline frees both; a caller that keeps the mesh
// (the service's sessions) passes no-ops.
struct PreparedRelease {
  std::function<void()> face_normals = [] {};
  std::function<void()> mesh = [] {};
};

// The stages from the reference patches on.
RemeshOutcome remesh_stages(const PreparedMesh& prepared, const PreparedRelease& release,
                            const ControlSpace& control_space, const PipelineParameters& p,
                            const PipelineProgress& progress);

}  // namespace

double PipelineParameters::effective_curvature_ratio() const {
  if (curvature_ratio > 0.0) return curvature_ratio;
  return hausdorff > 0.0 ? kHausdorffModeCurvatureRatio : 0.15;
}

void PipelineParameters::validate() const {
  if (!finite_in(h_min, 1e-9, 10.0)) bad_parameter("h_min", "must be in [1e-9, 10] × D");
  if (!finite_in(h_max, h_min, 10.0)) bad_parameter("h_max", "must be in [h_min, 10] × D");
  if (curvature_ratio != 0.0 && !finite_in(curvature_ratio, 1e-4, 100.0))
    bad_parameter("curvature_ratio", "must be in [1e-4, 100] (0 = automatic)");
  if (!finite_in(max_anisotropy, 1.0, 1e4)) bad_parameter("max_anisotropy", "must be in [1, 1e4]");
  if (!finite_in(gradation, 1.0001, 1e3)) bad_parameter("gradation", "must be in [1.0001, 1000]");
  if (layers < 1 || layers > 8) bad_parameter("layers", "must be in [1, 8]");
  if (!finite_in(sharp_angle_degrees, 0.0, 180.0))
    bad_parameter("sharp_angle", "must be in [0, 180] degrees");
  if (!finite_in(hausdorff, 0.0, 1.0)) bad_parameter("hausdorff", "must be in [0, 1] × D");
  if (!finite_in(source_thinning, 0.0, 1.0))
    bad_parameter("source_thinning", "must be in [0, 1] (0 = off)");
  if (method != BuildMethod::kIntersection && method != BuildMethod::kAverage)
    bad_parameter("method", "must be INT or AVE");
  if (threads < 0 || threads > 1024) bad_parameter("threads", "must be in [0, 1024]");
  if (quality.hausdorff_samples > 100'000'000)
    bad_parameter("quality_samples", "must be at most 1e8");
}

const char* to_string(PipelineStage stage) {
  switch (stage) {
    case PipelineStage::kPrepare:
      return "prepare";
    case PipelineStage::kSources:
      return "sources";
    case PipelineStage::kControlSpace:
      return "control_space";
    case PipelineStage::kTriangulate:
      return "triangulate";
    case PipelineStage::kReference:
      return "reference";
    case PipelineStage::kRemesh:
      return "remesh";
    case PipelineStage::kQuality:
      return "quality";
  }
  return "unknown";
}

BuiltControlSpace build_octree_control_space(const PreparedMesh& prepared,
                                             const PipelineParameters& p) {
  p.validate();
  const auto limit = thread_limit(p.threads);
  const double d = prepared.diagonal;
  SourceGenerationOptions so = SourceGenerationOptions::for_diagonal(d);
  so.sizing.h_min = p.h_min * d;
  so.sizing.h_max = p.h_max * d;
  so.sizing.gamma_c = p.effective_curvature_ratio();
  so.sizing.gamma_a = p.max_anisotropy;
  so.sizing.chord_tolerance = kChordToleranceShare * p.hausdorff * d;
  so.neighbourhood.layers = p.layers;
  so.reuse = p.reuse;
  so.thinning = p.source_thinning;
  so.threads = p.threads;
  ControlSpaceParameters cp;
  cp.h_min = so.sizing.h_min;
  cp.h_max = so.sizing.h_max;
  cp.beta = p.gradation;
  BuiltControlSpace out;
  out.space = std::make_unique<OctreeControlSpace>(bounding_box(prepared.mesh), cp);
  if (p.method == BuildMethod::kIntersection) {
    // INT inserts in the sources' order, one at a time: it runs beside the fits of later faces
    // (its time falls in the sources stage) and gives build()'s field bit for bit. A mesh that
    // preparation renumbered in Z-order has its sources scrambled first (intersection_order.hpp).
    const auto insert = [&](std::span<const MetricSource> s) { out.space->insert_unsmoothed(s); };
    if (prepared.report.spatially_reordered) {
      ScrambledSourceStream scrambled(insert);
      out.sources = stream_mesh_sources(prepared, so,
                                        [&](std::span<const MetricSource> s) { scrambled.add(s); });
      const auto last_window = Clock::now();
      scrambled.finish();
      out.sources.seconds += seconds_since(last_window);
    } else {
      out.sources = stream_mesh_sources(prepared, so, insert);
    }
    const auto t0 = Clock::now();
    out.space->smooth();
    out.build_seconds = seconds_since(t0);
    return out;
  }
  GeneratedSources generated = generate_mesh_sources(prepared, so);
  out.sources = generated.stats;
  const auto t0 = Clock::now();
  out.space->build(generated.sources, p.method);
  out.build_seconds = seconds_since(t0);
  return out;
}

std::unique_ptr<ControlSpace> build_control_space(const PreparedMesh& prepared,
                                                  const PipelineParameters& p,
                                                  StageTimes* stage_seconds,
                                                  SourceStatistics* sources) {
  BuiltControlSpace built = build_octree_control_space(prepared, p);
  if (sources) *sources = built.sources;
  if (stage_seconds) {
    stage_seconds->emplace_back(to_string(PipelineStage::kSources), built.sources.seconds);
    stage_seconds->emplace_back(to_string(PipelineStage::kControlSpace), built.build_seconds);
  }
  return std::move(built.space);
}

RemeshOutcome remesh_with_control_space(const PreparedMesh& prepared,
                                        const ControlSpace& control_space,
                                        const PipelineParameters& p,
                                        const PipelineProgress& progress) {
  return remesh_stages(prepared, PreparedRelease{}, control_space, p, progress);
}

namespace {

RemeshOutcome remesh_stages(const PreparedMesh& prepared, const PreparedRelease& release,
                            const ControlSpace& control_space, const PipelineParameters& p,
                            const PipelineProgress& progress) {
  p.validate();
  const auto limit = thread_limit(p.threads);
  const StageReporter reporter(progress);
  RemeshOutcome out;
  auto t0 = Clock::now();
  reporter.report(PipelineStage::kReference, 0.0);
  release_free_heap_pages();
  // The patches first, from the prepared mesh alone: it is then freed before the triangulated
  // copy is indexed, and its face normals before that copy is made (on bunny_loop2 the
  // prepared mesh, the start mesh and the patches side by side were the memory peak).
  ReferencePatches patches(prepared, control_space);
  release.face_normals();
  double reference_seconds = seconds_since(t0);
  const double diagonal = prepared.diagonal;
  const InputFeatures features = input_features(prepared);
  std::optional<ReferenceGeometry> reference;
  {
    // Scoped: the remesh edits the start mesh itself, and the mesh it leaves is dropped here.
    // (OpenMesh meshes cannot be moved, std::move copies them, so no copy is kept beside it.)
    t0 = Clock::now();
    reporter.report(PipelineStage::kTriangulate, 0.0);
    TriangulatedMesh start = triangulate_polygons(prepared);
    release.mesh();  // prepared is not read from here on
    release_free_heap_pages();
    const double triangulate_seconds = seconds_since(t0);

    t0 = Clock::now();
    reference.emplace(std::move(patches), start);
    // The BVH's build arrays (27 MB of centroids on bunny_loop2) are freed in pieces that glibc
    // keeps resident under the remesh state's arrays.
    release_free_heap_pages();
    reference_seconds += seconds_since(t0);
    out.quality.stage_seconds.emplace_back(to_string(PipelineStage::kReference), reference_seconds);
    out.quality.stage_seconds.emplace_back(to_string(PipelineStage::kTriangulate),
                                           triangulate_seconds);
    // Only the reference reads the triangles' polygons: 4.4 MB on bunny_loop2, through the peak.
    std::vector<std::uint32_t>().swap(start.face_polygon);
    RemeshParameters rp = p.remesh;
    if (p.hausdorff > 0.0) rp.hausdorff_tolerance = kToleranceShare * p.hausdorff * diagonal;

    t0 = Clock::now();
    out.result = remesh(std::move(start), *reference, control_space, rp, [&](double fraction) {
      return !progress || progress(PipelineStage::kRemesh, fraction);
    });
  }
  out.quality.stage_seconds.emplace_back(to_string(PipelineStage::kRemesh), seconds_since(t0));

  if (p.measure_quality) {
    t0 = Clock::now();
    reporter.report(PipelineStage::kQuality, 0.0);
    StageTimes times = std::move(out.quality.stage_seconds);
    QualityOptions quality = p.quality;  // a cancelled call stops within the sampling too
    quality.on_progress = [&](double f) { reporter.report(PipelineStage::kQuality, f); };
    // The report compares with the triangulated input, which the remesh has edited; the
    // reference holds its triangles, in its order, already in a BVH.
    out.quality =
        measure_quality(out.result.mesh, reference->input_triangles(), &control_space, quality);
    count_features(features, out.result, out.quality);
    out.quality.hausdorff_requested = p.hausdorff;
    out.quality.stage_seconds = std::move(times);
    out.quality.stage_seconds.emplace_back(to_string(PipelineStage::kQuality), seconds_since(t0));
  }
  return out;
}

}  // namespace

PipelineOutput run_remesh_pipeline(PolygonSoup soup, const PipelineParameters& p,
                                   const PipelineProgress& progress) {
  p.validate();
  const StageReporter reporter(progress);
  PipelineOutput out;
  StageTimes times;
  auto t0 = Clock::now();
  reporter.report(PipelineStage::kPrepare, 0.0);
  PrepOptions po;
  po.sharp_angle_degrees = p.sharp_angle_degrees;
  // On the heap, so that it can be freed part-way (new T(f()) builds it in place: OpenMesh
  // meshes cannot be moved, a move copies them).
  std::unique_ptr<PreparedMesh> prepared(new PreparedMesh(prepare_mesh(std::move(soup), po)));
  out.input = {prepared->mesh.n_vertices(), prepared->mesh.n_faces(), prepared->diagonal,
               prepared->report.spatially_reordered};
  times.emplace_back(to_string(PipelineStage::kPrepare), seconds_since(t0));
  reporter.report(PipelineStage::kSources, 0.0);
  // Preparation's freed temporaries stay resident in the heap while the sources' large arrays
  // are mapped anew beside them: on bunny_loop2 ~110 MB, the sources and control-space stages'
  // peak 344 -> 253 MB once they are handed back.
  release_free_heap_pages();
  out.control_space = build_control_space(*prepared, p, &times, &out.sources);
  const PreparedRelease release{[&] { prepared->mesh.release_face_normals(); },
                                [&] { prepared.reset(); }};
  out.outcome = remesh_stages(*prepared, release, *out.control_space, p, progress);
  StageTimes& later = out.outcome.quality.stage_seconds;
  times.insert(times.end(), later.begin(), later.end());
  later = std::move(times);
  return out;
}

}  // namespace acsmesh
