#include "acsmesh/source_generation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>
#include <Eigen/Geometry>

#include "acsmesh/curve_fit.hpp"
#include "acsmesh/feature_chain.hpp"
#include "acsmesh/input_error.hpp"

namespace acsmesh {

const char* to_string(ReuseMode mode) {
  switch (mode) {
    case ReuseMode::kFaceOnly:
      return "0";
    case ReuseMode::kFirstRing:
      return "01";
    case ReuseMode::kTwoRings:
      return "012";
  }
  return "?";
}

std::optional<ReuseMode> reuse_mode_from_string(std::string_view text) {
  if (text == "0") return ReuseMode::kFaceOnly;
  if (text == "01") return ReuseMode::kFirstRing;
  if (text == "012") return ReuseMode::kTwoRings;
  return std::nullopt;
}

SourceGenerationOptions SourceGenerationOptions::for_diagonal(double d) {
  SourceGenerationOptions o;
  o.sizing = CurvatureSizing::for_diagonal(d);
  return o;
}

void validate(const SourceGenerationOptions& o) {
  validate(o.sizing);
  auto bad = [](const char* name, const std::string& why) {
    throw InputError(InputError::Kind::kInvalidParameter, "sources", name, why);
  };
  if (o.neighbourhood.layers < 0 || o.neighbourhood.layers > 16)
    bad("layers", "must be in [0, 16]");
  if (o.neighbourhood.min_points < 6 || o.neighbourhood.min_points > 10000)
    bad("min_points", "must be in [6, 10000] (a quadric has 6 coefficients)");
  if (o.neighbourhood.max_layers < o.neighbourhood.layers || o.neighbourhood.max_layers > 32)
    bad("max_layers", "must be in [layers, 32]");
  if (!(o.acceptance > 0) || !std::isfinite(o.acceptance)) bad("acceptance", "must be > 0");
  if (!(o.thinning >= 0 && o.thinning <= 1)) bad("thinning", "must be in [0, 1] (0 = off)");
  if (o.wide_fit_layers < 0 || o.wide_fit_layers > 32)
    bad("wide_fit_layers", "must be in [0, 32] (0 = off)");
  if (!(o.wide_fit_share >= 0 && o.wide_fit_share <= 1))
    bad("wide_fit_share", "must be in [0, 1] (0 = off)");
  if (!(o.reuse_normal_cos >= -1 && o.reuse_normal_cos <= 1))
    bad("reuse_normal_cos", "must be in [-1, 1]");
  if (o.contour_edges_each_side < 1 || o.contour_edges_each_side > 64)
    bad("contour_edges_each_side", "must be in [1, 64]");
  if (o.threads < 0 || o.threads > 1024) bad("threads", "must be in [0, 1024]");
}

namespace {

// Per-thread worker: fits, curvature sources and contour sources for single faces.
class FaceWorker {
 public:
  FaceWorker(const PreparedMesh& prepared, const SourceGenerationOptions& options)
      : prepared_(prepared), options_(options), gatherer_(prepared) {}

  const FaceNeighbourhood& neighbourhood() const { return nb_; }

  // Gathers the face's point set and fits; `tolerance` receives the acceptance bound.
  QuadricFit fit(OpenMesh::FaceHandle f, double& tolerance) {
    last_fit_wide_ = false;
    gatherer_.gather(f, options_.neighbourhood, nb_);
    tolerance = options_.acceptance * nb_.average_radius;
    QuadricFit q = QuadricFit::fit(nb_.points, nb_.centre, face_normal(f), tolerance);
    paper_radius_ = nb_.average_radius;
    const double wide_tolerance = options_.wide_fit_share * options_.sizing.chord_tolerance;
    if (!q.ok() || options_.wide_fit_layers <= nb_.layers_used || !(wide_tolerance > 0)) return q;
    // Tolerance-scale fit: when a quadric over more rings passes every point within a share of
    // the chord tolerance, the surface's undulation at the paper's few rings is below what the
    // sizes must resolve, and the wider curvature is the one an element spanning it sees.
    const Narrow narrow{nb_.points.size(), nb_.faces.size(), nb_.ring_start.size(),
                        nb_.layers_used};
    gatherer_.extend(options_.wide_fit_layers, options_.neighbourhood, nb_);
    QuadricFit wide = QuadricFit::fit(nb_.points, nb_.centre, face_normal(f), wide_tolerance);
    if (wide.ok()) {
      // `tolerance` stays the paper's: contour chains are judged as before.
      ++wide_fits_;
      last_fit_wide_ = true;
      return wide;
    }
    narrow.restore(nb_, paper_radius_);  // reuse and thinning offer the rings of the fit used
    return q;
  }

  std::size_t take_wide_fits() { return std::exchange(wide_fits_, 0); }

  // The fit's normal over face g agrees with g's own normal.
  bool normal_agrees(const QuadricFit& q, OpenMesh::FaceHandle g) const {
    const Eigen::Vector3d centre = face_centroid(prepared_.mesh, g);
    return q.normal_at(centre).dot(face_normal(g)) >= options_.reuse_normal_cos;
  }

  // A face along a boundary or sharp edge keeps its own fit: its contour sources come from it.
  bool on_feature(OpenMesh::FaceHandle g) const {
    const PolyMesh& mesh = prepared_.mesh;
    for (auto h : mesh.fh_range(g)) {
      if (prepared_.is_feature_edge(mesh.edge_handle(h))) return true;
    }
    return false;
  }

  // Whether the fit just made for a face stands for its neighbours under source thinning: the
  // points of the paper's rings around it lie within `thinning` of its smaller size, or it is a
  // tolerance-scale fit. Such a quadric passes all four rings within half the chord tolerance,
  // and a face of its first two rings would fit over nearly the same points.
  bool fit_stands_for_rings(const PrincipalCurvatures& pc) const {
    if (!(options_.thinning > 0)) return false;
    if (last_fit_wide_) return true;
    const Eigen::Vector3d h = curvature_sizes(pc.k1, pc.k2, options_.sizing);
    return paper_radius_ <= options_.thinning * std::min(h(0), h(1));
  }

  Eigen::Vector3d face_normal(OpenMesh::FaceHandle f) const {
    return to_eigen(prepared_.mesh.normal(f));
  }

  // The curvature source of face f from a fit (its own or a neighbour's).
  bool face_source(const QuadricFit& q, OpenMesh::FaceHandle f, MetricSource& source,
                   FaceCurvature& curvature) const {
    const Eigen::Vector3d centre = face_centroid(prepared_.mesh, f);
    const PrincipalCurvatures pc = q.curvatures_at(centre);
    if (!std::isfinite(pc.k1) || !std::isfinite(pc.k2) || !pc.d1.allFinite()) return false;
    source.position = q.project(centre);
    source.metric = metric_from_curvature(pc.k1, pc.k2, pc.d1, pc.d2, pc.normal, options_.sizing);
    source.origin = SourceOrigin::kFaceCurvature;
    curvature.valid = true;
    curvature.position = source.position;
    curvature.curvatures = pc;
    return true;
  }

  // Contour sources along the feature edges of face f, on the surface of fit q.
  void contour_sources(const QuadricFit& q, double tolerance, OpenMesh::FaceHandle f,
                       std::vector<MetricSource>& out, SourceStatistics& stats) {
    const PolyMesh& mesh = prepared_.mesh;
    for (auto h : mesh.fh_range(f)) {
      const OpenMesh::EdgeHandle e = mesh.edge_handle(h);
      if (!prepared_.is_feature_edge(e)) continue;
      ++stats.contour_edges;
      const auto chain = feature_chain(prepared_, e, options_.contour_edges_each_side);
      raw_.clear();
      chain_.clear();
      double length = 0.0;
      for (auto v : chain) {
        raw_.push_back(to_eigen(mesh.point(v)));
        chain_.push_back(q.project(raw_.back()));
        if (raw_.size() > 1) length += (raw_.back() - raw_[raw_.size() - 2]).norm();
      }
      const Eigen::Vector3d p0 = to_eigen(mesh.point(mesh.from_vertex_handle(h)));
      const Eigen::Vector3d p1 = to_eigen(mesh.point(mesh.to_vertex_handle(h)));
      // Straight enough when the sagitta stays below that of a curve whose size γc/κ would
      // reach h_max: such a contour cannot refine the metric.
      const double straight = std::max(
          1e-9 * length, options_.sizing.gamma_c / options_.sizing.h_max * length * length / 8.0);
      // The paper projects the chain onto the face's quadric, which removes noise. On exact
      // (CAD) data the projection only adds the quadric's own model error (16 % in curvature on
      // a 20-gon rim), so a chain that already is a smooth curve to 2e-4 of its length is
      // used as it is; a noisy one is projected and smoothed by a least-squares parabola.
      const Eigen::Vector3d edge_mid = 0.5 * (p0 + p1);
      const Eigen::Vector3d mid = q.project(edge_mid);
      CurveFit c = CurveFit::fit(raw_, edge_mid, straight, 2e-4 * length);
      if (c.result() != CurveFitResult::kCurved && c.result() != CurveFitResult::kStraight) {
        c = CurveFit::fit(chain_, mid, straight, tolerance, 2);
      }
      if (c.result() == CurveFitResult::kStraight) {
        ++stats.contour_straight;
        continue;
      }
      if (c.result() != CurveFitResult::kCurved || !(c.curvature() > 0)) {
        ++stats.contour_failed;
        continue;
      }
      out.push_back(contour_source(mid, c.tangent(), c.curvature(), face_normal(f)));
      ++stats.contour_sources;
    }
  }

 private:
  // Size γc/κ along the tangent (with the chord bound), γa times that across, within bounds.
  MetricSource contour_source(const Eigen::Vector3d& at, const Eigen::Vector3d& tangent,
                              double kappa, const Eigen::Vector3d& normal) const {
    const CurvatureSizing& s = options_.sizing;
    double h = s.gamma_c / kappa;
    if (s.chord_tolerance > 0) h = std::min(h, std::sqrt(8.0 * s.chord_tolerance / kappa));
    h = std::clamp(h, s.h_min, s.h_max);
    const double across = std::min(s.h_max, s.gamma_a * h);
    Eigen::Vector3d u = normal - normal.dot(tangent) * tangent;
    if (u.norm() < 1e-8) u = tangent.unitOrthogonal();
    u.normalize();
    Eigen::Matrix3d r;
    r.col(0) = tangent;
    r.col(1) = u;
    r.col(2) = tangent.cross(u);
    MetricSource src;
    src.position = at;
    src.metric = Metric::from_sizes(h, across, across, r);
    src.origin = SourceOrigin::kContourCurvature;
    return src;
  }

  // The extent of the paper's neighbourhood, kept while a wider one is tried.
  struct Narrow {
    std::size_t points, faces, rings;
    int layers_used;
    void restore(FaceNeighbourhood& nb, double average_radius) const {
      nb.points.resize(points);
      nb.faces.resize(faces);
      nb.ring_start.resize(rings);
      nb.layers_used = layers_used;
      nb.average_radius = average_radius;
    }
  };

  const PreparedMesh& prepared_;
  const SourceGenerationOptions& options_;
  NeighbourhoodGatherer gatherer_;
  std::size_t wide_fits_ = 0;
  bool last_fit_wide_ = false;  // the last fit() returned a tolerance-scale fit
  double paper_radius_ = 0.0;  // mean point distance over the paper's rings, last fit
  FaceNeighbourhood nb_;
  std::vector<Eigen::Vector3d> raw_, chain_;
};

void count_fit(const QuadricFit& q, SourceStatistics& stats) {
  ++stats.fits;
  if (q.ok()) {
    ++stats.accepted_fits;
  } else {
    ++stats.rejected[static_cast<std::size_t>(q.rejection())];
  }
}

void add_stats(SourceStatistics& total, const SourceStatistics& part) {
  total.fits += part.fits;
  total.accepted_fits += part.accepted_fits;
  for (std::size_t k = 0; k < total.rejected.size(); ++k) total.rejected[k] += part.rejected[k];
  total.face_sources += part.face_sources;
  total.contour_edges += part.contour_edges;
  total.contour_sources += part.contour_sources;
  total.contour_straight += part.contour_straight;
  total.contour_failed += part.contour_failed;
  total.reused += part.reused;
  total.reuse_refused += part.reuse_refused;
  total.thinned += part.thinned;
  total.wide_fits += part.wide_fits;
}

// Mode "0": every face fits on its own, or with thinning is stood for by an earlier face of its
// chunk, so chunks of faces are fitted in parallel (a TBB pipeline) and handed to `consume` in
// face order as they complete: a sequential consumer (the control space's INT insertion) runs
// beside the fits of later chunks, and the result does not depend on the thread count. Face
// sources come in face order, then the contour sources chunk by chunk. A bounded number of
// chunks is in flight, so a consumer that does not keep the sources never holds them all.
// `curvatures`, when given, gets each face's curvature by index.
void stream_face_only(const PreparedMesh& prepared, const SourceGenerationOptions& options,
                      const SourceConsumer& consume, SourceStatistics& stats,
                      std::vector<FaceCurvature>* curvatures) {
  const std::size_t n = prepared.mesh.n_faces();
  constexpr std::size_t kChunk = 1024;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  struct Piece {
    std::vector<MetricSource> faces, contours;
    SourceStatistics stats;
  };
  // One worker per thread: its scratch marks span the whole mesh, too costly to build per chunk.
  tbb::enumerable_thread_specific<FaceWorker> workers(
      [&] { return FaceWorker(prepared, options); });
  auto fit_chunk = [&](std::size_t c) {
    auto piece = std::make_shared<Piece>();
    FaceWorker& worker = workers.local();
    const std::size_t begin = c * kChunk, end = std::min(n, (c + 1) * kChunk);
    // Thinning stays within the chunk, so chunks are independent and the result does not
    // depend on the thread count: a face stood for by an earlier one of its chunk is skipped.
    std::vector<char> stood_for(options.thinning > 0 ? end - begin : 0, 0);
    for (std::size_t i = begin; i < end; ++i) {
      if (!stood_for.empty() && stood_for[i - begin]) continue;
      OpenMesh::FaceHandle f(static_cast<int>(i));
      double tolerance = 0.0;
      QuadricFit q = worker.fit(f, tolerance);
      count_fit(q, piece->stats);
      piece->stats.wide_fits += worker.take_wide_fits();
      if (!q.ok()) continue;
      MetricSource source;
      FaceCurvature fc;
      if (!worker.face_source(q, f, source, fc)) continue;
      piece->faces.push_back(source);
      ++piece->stats.face_sources;
      if (curvatures) (*curvatures)[i] = fc;
      if (options.contour_sources) {
        worker.contour_sources(q, tolerance, f, piece->contours, piece->stats);
      }
      if (stood_for.empty() || !worker.fit_stands_for_rings(fc.curvatures)) continue;
      const FaceNeighbourhood& nb = worker.neighbourhood();
      const int last_ring = std::min<int>(2, static_cast<int>(nb.ring_start.size()) - 2);
      for (int k = nb.ring_start[1]; k < nb.ring_start[last_ring + 1]; ++k) {
        const auto g = static_cast<std::size_t>(nb.faces[k]);
        if (g <= i || g >= end || stood_for[g - begin]) continue;
        const OpenMesh::FaceHandle face_g(nb.faces[k]);
        if (worker.on_feature(face_g) || !worker.normal_agrees(q, face_g)) continue;
        stood_for[g - begin] = 1;
        ++piece->stats.thinned;
      }
    }
    return piece;
  };
  std::vector<MetricSource> contours;
  std::size_t next = 0;
  auto next_chunk = [&](tbb::flow_control& control) -> std::size_t {
    if (next == chunks) control.stop();
    return next++;
  };
  auto hand_over = [&](const std::shared_ptr<Piece>& piece) {
    add_stats(stats, piece->stats);
    contours.insert(contours.end(), piece->contours.begin(), piece->contours.end());
    if (!piece->faces.empty()) consume(piece->faces);
  };
  const auto tokens = static_cast<std::size_t>(4 * tbb::this_task_arena::max_concurrency());
  tbb::parallel_pipeline(
      tokens, tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order, next_chunk) &
                  tbb::make_filter<std::size_t, std::shared_ptr<Piece>>(tbb::filter_mode::parallel,
                                                                        fit_chunk) &
                  tbb::make_filter<std::shared_ptr<Piece>, void>(tbb::filter_mode::serial_in_order,
                                                                 hand_over));
  if (!contours.empty()) consume(contours);
}

// Modes "01"/"012": greedy in face order; a fit also serves the uncovered faces of its first
// one or two rings that pass the reuse checks. Sequential, hence deterministic.
void generate_with_reuse(const PreparedMesh& prepared, const SourceGenerationOptions& options,
                         GeneratedSources& result) {
  const PolyMesh& mesh = prepared.mesh;
  const std::size_t n = mesh.n_faces();
  const int rings = options.reuse == ReuseMode::kFirstRing ? 1 : 2;
  std::vector<std::optional<MetricSource>> per_face(n);
  std::vector<MetricSource> contours;
  std::vector<bool> covered(n, false);
  std::vector<int> reached;
  FaceWorker worker(prepared, options);
  SourceStatistics& stats = result.stats;

  auto serve = [&](const QuadricFit& q, double tolerance, OpenMesh::FaceHandle g) {
    MetricSource src;
    FaceCurvature fc;
    if (!worker.face_source(q, g, src, fc)) return false;
    per_face[g.idx()] = src;
    covered[g.idx()] = true;
    ++stats.face_sources;
    if (options.keep_face_curvatures) result.face_curvatures[g.idx()] = fc;
    if (options.contour_sources) worker.contour_sources(q, tolerance, g, contours, stats);
    return true;
  };

  for (std::size_t i = 0; i < n; ++i) {
    if (covered[i]) continue;
    OpenMesh::FaceHandle f(static_cast<int>(i));
    double tolerance = 0.0;
    QuadricFit q = worker.fit(f, tolerance);
    count_fit(q, stats);
    stats.wide_fits += worker.take_wide_fits();
    if (!q.ok() || !serve(q, tolerance, f)) continue;
    const FaceNeighbourhood& nb = worker.neighbourhood();
    const int last_ring = std::min<int>(rings, static_cast<int>(nb.ring_start.size()) - 2);
    if (last_ring < 1) continue;
    reached.assign(nb.faces.begin(), nb.faces.end());
    std::sort(reached.begin(), reached.end());
    const std::vector<int> offered(nb.faces.begin() + nb.ring_start[1],
                                   nb.faces.begin() + nb.ring_start[last_ring + 1]);
    for (int gi : offered) {
      if (covered[gi]) continue;
      OpenMesh::FaceHandle g(gi);
      if (options.reuse_checks) {
        // Interior: every neighbour of g took part in the fit, so g is not at its rim where a
        // quadric's curvature is least reliable.
        bool interior = true;
        for (auto h : mesh.fh_range(g)) {
          if (prepared.is_feature_edge(mesh.edge_handle(h))) continue;
          OpenMesh::FaceHandle o = mesh.opposite_face_handle(h);
          if (o.is_valid() && !std::binary_search(reached.begin(), reached.end(), o.idx())) {
            interior = false;
            break;
          }
        }
        if (!interior || !worker.normal_agrees(q, g)) {
          ++stats.reuse_refused;
          continue;
        }
      }
      if (serve(q, tolerance, g)) ++stats.reused;
    }
  }
  result.sources.reserve(result.sources.size() + stats.face_sources + contours.size());
  for (auto& s : per_face) {
    if (s) result.sources.push_back(*s);
  }
  result.sources.insert(result.sources.end(), contours.begin(), contours.end());
}

tbb::task_arena source_arena(const SourceGenerationOptions& options) {
  return tbb::task_arena(options.threads > 0 ? options.threads
                                             : tbb::this_task_arena::max_concurrency());
}

}  // namespace

GeneratedSources generate_mesh_sources(const PreparedMesh& prepared,
                                       const SourceGenerationOptions& options) {
  validate(options);
  const auto t0 = std::chrono::steady_clock::now();
  GeneratedSources result;
  result.stats.faces = prepared.mesh.n_faces();
  if (options.keep_face_curvatures) result.face_curvatures.assign(prepared.mesh.n_faces(), {});
  if (options.reuse == ReuseMode::kFaceOnly) {
    // Room for the contour sources too, at most one a face beside each feature edge: appending
    // them must not reallocate (and copy) the face sources (bunny_loop2: 1.1 M of 104 bytes).
    std::size_t most_contours = 0;
    if (options.contour_sources) {
      for (auto e : prepared.mesh.edges()) {
        if (prepared.is_feature_edge(e)) most_contours += prepared.mesh.is_boundary(e) ? 1 : 2;
      }
    }
    std::vector<MetricSource>& sources = result.sources;
    sources.reserve(prepared.mesh.n_faces() + most_contours);
    tbb::task_arena arena = source_arena(options);
    arena.execute([&] {
      stream_face_only(
          prepared, options,
          [&](std::span<const MetricSource> piece) {
            sources.insert(sources.end(), piece.begin(), piece.end());
          },
          result.stats, options.keep_face_curvatures ? &result.face_curvatures : nullptr);
    });
  } else {
    generate_with_reuse(prepared, options, result);
  }
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

SourceStatistics stream_mesh_sources(const PreparedMesh& prepared,
                                     const SourceGenerationOptions& options,
                                     const SourceConsumer& consume) {
  if (options.reuse != ReuseMode::kFaceOnly || options.keep_face_curvatures) {
    // The reuse modes are sequential anyway, and the curvatures come with the whole result:
    // all first, then handed over at once.
    GeneratedSources all = generate_mesh_sources(prepared, options);
    if (!all.sources.empty()) consume(all.sources);
    return all.stats;
  }
  validate(options);
  const auto t0 = std::chrono::steady_clock::now();
  SourceStatistics stats;
  stats.faces = prepared.mesh.n_faces();
  tbb::task_arena arena = source_arena(options);
  arena.execute([&] { stream_face_only(prepared, options, consume, stats, nullptr); });
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

}  // namespace acsmesh
