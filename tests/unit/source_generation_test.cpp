#include "acsmesh/source_generation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "acsmesh/analytic_sources.hpp"
#include "acsmesh/input_error.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/metric_nonconformity.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/t1_mesh_generator.hpp"
#include "remesh_test_support.hpp"
#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

GeneratedSources sources_of(const PreparedMesh& prepared, ReuseMode reuse = ReuseMode::kFaceOnly,
                            int threads = 0) {
  SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.keep_face_curvatures = true;
  o.reuse = reuse;
  o.threads = threads;
  return generate_mesh_sources(prepared, o);
}

// Relative errors of |k1| and |k2| against 1/r over every face with an accepted fit.
std::vector<double> sphere_errors(const GeneratedSources& g, double r) {
  std::vector<double> err;
  for (const auto& fc : g.face_curvatures) {
    if (!fc.valid) continue;
    err.push_back(std::abs(std::abs(fc.curvatures.k1) * r - 1));
    err.push_back(std::abs(std::abs(fc.curvatures.k2) * r - 1));
  }
  return err;
}

void expect_sphere_accuracy(const PolygonSoup& soup, double r, const char* name) {
  PreparedMesh prepared = prepare_mesh(soup);
  GeneratedSources g = sources_of(prepared);
  std::vector<double> err = sphere_errors(g, r);
  ASSERT_GT(err.size(), 1.8 * prepared.mesh.n_faces()) << name << ": too many rejected fits";
  double median = quantile(err, 0.5), p95 = quantile(err, 0.95);
  std::printf("%s: %zu faces, median %.4f %%, p95 %.4f %%\n", name, prepared.mesh.n_faces(),
              100 * median, 100 * p95);
  EXPECT_LE(median, 0.01) << name;
  EXPECT_LE(p95, 0.05) << name;
}

TEST(SourceGeneration, SphereCurvatureUniformTriangles) {
  expect_sphere_accuracy(testing::icosphere(3.0, 4), 3.0, "icosphere");
}

TEST(SourceGeneration, SphereCurvatureIrregularTriangles) {
  expect_sphere_accuracy(testing::icosphere(0.02, 4, 0.3, 7), 0.02, "jittered icosphere");
}

TEST(SourceGeneration, SphereCurvatureQuads) {
  expect_sphere_accuracy(testing::cube_sphere(50.0, 24), 50.0, "cube sphere");
}

TEST(SourceGeneration, CylinderCurvatureAndAxis) {
  const double r = 0.5, h = 4.0;
  // 96 cells around (3.75° each): the quadric's bias grows with (cell/r)², ~3 % at 48 cells.
  PreparedMesh prepared = prepare_mesh(testing::tube(r, h, 96, 120));
  GeneratedSources g = sources_of(prepared);
  std::vector<double> k1_err, k2_abs, axis_deg;
  for (std::size_t f = 0; f < g.face_curvatures.size(); ++f) {
    const auto& fc = g.face_curvatures[f];
    if (!fc.valid || fc.position.z() < 0.5 || fc.position.z() > h - 0.5) continue;  // interior
    k1_err.push_back(std::abs(std::abs(fc.curvatures.k1) * r - 1));
    k2_abs.push_back(std::abs(fc.curvatures.k2) * r);
    axis_deg.push_back(std::acos(std::min(1.0, std::abs(fc.curvatures.d2.z()))) * 180 / M_PI);
  }
  ASSERT_GT(k1_err.size(), 1000u);
  EXPECT_LE(quantile(k1_err, 0.5), 0.01);
  EXPECT_LE(quantile(k1_err, 0.95), 0.05);
  EXPECT_LE(quantile(k2_abs, 0.95), 0.01);
  EXPECT_LE(quantile(axis_deg, 1.0), 5.0);
}

// The contour sources of a curve of radius R ask for γc·R along the tangent (curvature 1/R).
void expect_contour_radius(const GeneratedSources& g, double radius, const char* name,
                           double q = 1.0, double bound = 0.05) {
  std::vector<double> err;
  for (const auto& s : g.sources) {
    if (s.origin != SourceOrigin::kContourCurvature) continue;
    double h_tangent = s.metric.sizes()(0);
    err.push_back(std::abs(h_tangent / (0.15 * radius) - 1));
  }
  ASSERT_GT(err.size(), 10u) << name;
  std::printf("%s: %zu contour sources, median %.3f %%, max %.3f %%\n", name, err.size(),
              100 * quantile(err, 0.5), 100 * quantile(err, 1.0));
  EXPECT_LE(quantile(err, q), bound) << name;
}

TEST(SourceGeneration, ContourCurvatureOnHemisphereBoundary) {
  const double r = 2.0;
  PreparedMesh prepared = prepare_mesh(testing::hemisphere(r, 64, 16));
  GeneratedSources g = sources_of(prepared);
  EXPECT_GT(g.stats.contour_sources, 0u);
  expect_contour_radius(g, r, "hemisphere rim");
}

TEST(SourceGeneration, ContourCurvatureOnNoisyHemisphereBoundary) {
  // Radial noise of 0.1 % of r on every vertex: the raw rim is no smooth curve any more, so
  // the chain is projected onto the face's quadric first, which removes most of the noise.
  const double r = 2.0;
  PolygonSoup soup = testing::hemisphere(r, 64, 16);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> noise(-1e-3, 1e-3);
  for (auto& p : soup.points) p *= 1.0 + noise(rng);
  PreparedMesh prepared = prepare_mesh(soup);
  // Curvature is a second derivative: noise of 1 % of an edge still scatters single
  // estimates, so the median is what is bounded here.
  expect_contour_radius(sources_of(prepared), r, "noisy hemisphere rim", 0.5, 0.03);
}

TEST(SourceGeneration, ContourCurvatureOnCylinderRim) {
  const char* path = ACSMESH_TEST_DATA_DIR "/cylinder.obj";
  PreparedMesh prepared = prepare_mesh(read_mesh_file(path));
  GeneratedSources g = sources_of(prepared);
  // cylinder.obj: radius 1 around the y axis, 20-gon caps; the rim edges are sharp.
  expect_contour_radius(g, 1.0, "cylinder rim");
}

// The same sources, in the same order, bit for bit (call under ASSERT_NO_FATAL_FAILURE).
void expect_same_sources(const GeneratedSources& a, const GeneratedSources& b) {
  ASSERT_EQ(a.sources.size(), b.sources.size());
  for (std::size_t i = 0; i < a.sources.size(); ++i) {
    ASSERT_EQ(a.sources[i].position, b.sources[i].position) << i;
    ASSERT_TRUE(a.sources[i].metric == b.sources[i].metric) << i;
  }
}

TEST(SourceGeneration, IdenticalForOneAndTwoThreads) {
  PreparedMesh prepared = prepare_mesh(generate_t1_mesh({.seed = 3, .target_vertices = 4000}));
  GeneratedSources a = sources_of(prepared, ReuseMode::kFaceOnly, 1);
  GeneratedSources b = sources_of(prepared, ReuseMode::kFaceOnly, 2);
  ASSERT_NO_FATAL_FAILURE(expect_same_sources(a, b));
}

// Streamed sources are generate_mesh_sources's, in its order, in several pieces handed over one
// call at a time; the contour sources come last, as there. The reuse modes hand everything
// over at once.
TEST(SourceGeneration, StreamedInOrderOnePieceAtATime) {
  const PreparedMesh t1 = prepare_mesh(generate_t1_mesh({.seed = 3, .target_vertices = 4000}));
  const PreparedMesh cylinder = prepare_mesh(read_mesh_file(ACSMESH_TEST_DATA_DIR "/cylinder.obj"));
  for (const PreparedMesh* prepared : {&t1, &cylinder}) {
    for (ReuseMode reuse : {ReuseMode::kFaceOnly, ReuseMode::kFirstRing}) {
      SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared->diagonal);
      o.reuse = reuse;
      o.threads = 2;
      const GeneratedSources all = generate_mesh_sources(*prepared, o);
      std::vector<MetricSource> streamed;
      std::atomic<int> inside{0};
      int pieces = 0, overlaps = 0;
      const SourceStatistics stats =
          stream_mesh_sources(*prepared, o, [&](std::span<const MetricSource> piece) {
            if (inside.fetch_add(1) != 0) ++overlaps;
            ++pieces;
            streamed.insert(streamed.end(), piece.begin(), piece.end());
            inside.fetch_sub(1);
          });
      EXPECT_EQ(overlaps, 0);
      ASSERT_EQ(streamed.size(), all.sources.size());
      for (std::size_t i = 0; i < streamed.size(); ++i) {
        ASSERT_EQ(streamed[i].position, all.sources[i].position) << i;
        ASSERT_TRUE(streamed[i].metric == all.sources[i].metric) << i;
        ASSERT_EQ(streamed[i].origin, all.sources[i].origin) << i;
      }
      EXPECT_EQ(stats.fits, all.stats.fits);
      EXPECT_EQ(stats.face_sources, all.stats.face_sources);
      EXPECT_EQ(stats.contour_sources, all.stats.contour_sources);
      if (reuse == ReuseMode::kFaceOnly && prepared == &t1) {
        EXPECT_GT(pieces, 4);  // ~8 000 faces in pieces of 1 024
      } else if (reuse != ReuseMode::kFaceOnly) {
        EXPECT_EQ(pieces, 1);
      }
    }
  }
  EXPECT_GT(
      generate_mesh_sources(cylinder, SourceGenerationOptions::for_diagonal(cylinder.diagonal))
          .stats.contour_sources,
      0u);
}

// T1: the face sources ("0") against the analytic "F" metrics at the same points.
TEST(SourceGeneration, T1FaceSourcesMatchAnalyticMetric) {
  PreparedMesh prepared = prepare_mesh(generate_t1_mesh());
  auto surface = make_t1_surface();
  SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.contour_sources = false;
  for (ReuseMode mode : {ReuseMode::kFaceOnly, ReuseMode::kFirstRing, ReuseMode::kTwoRings}) {
    o.reuse = mode;
    GeneratedSources g = generate_mesh_sources(prepared, o);
    std::vector<Eigen::Vector3d> at;
    for (const auto& s : g.sources) at.push_back(s.position);
    std::vector<MetricSource> exact = analytic_sources(*surface, at, o.sizing);
    std::vector<double> delta;
    for (std::size_t i = 0; i < at.size(); ++i)
      delta.push_back(nonconformity_length_form(g.sources[i].metric, exact[i].metric));
    std::printf("T1 mode %s: %zu fits for %zu sources; delta_T median %.4f p95 %.4f max %.3f\n",
                to_string(mode), g.stats.fits, g.sources.size(), quantile(delta, 0.5),
                quantile(delta, 0.95), quantile(delta, 1.0));
    EXPECT_GT(g.sources.size(), 0.99 * prepared.mesh.n_faces());
    EXPECT_LE(quantile(delta, 0.5), 0.05);
    EXPECT_LE(quantile(delta, 0.95), 0.25);
    if (mode != ReuseMode::kFaceOnly) {
      EXPECT_LT(g.stats.fits, g.sources.size() / 2 + 1);
    }
  }
}

// δ_T between the INT fields built from two source sets, at every face centre.
std::vector<double> field_difference(const PreparedMesh& prepared, const CurvatureSizing& sizing,
                                     const GeneratedSources& a, const GeneratedSources& b) {
  ControlSpaceParameters cp;
  cp.h_min = sizing.h_min;
  cp.h_max = sizing.h_max;
  OctreeControlSpace from_a(bounding_box(prepared.mesh), cp);
  OctreeControlSpace from_b(bounding_box(prepared.mesh), cp);
  from_a.build(a.sources, BuildMethod::kIntersection);
  from_b.build(b.sources, BuildMethod::kIntersection);
  std::vector<double> delta;
  for (auto f : prepared.mesh.faces()) {
    const Eigen::Vector3d c = face_centroid(prepared.mesh, f);
    delta.push_back(nonconformity_length_form(from_a.metric_at(c), from_b.metric_at(c)));
  }
  std::printf("field at the face centres: delta_T median %.4f p95 %.4f max %.3f\n",
              quantile(delta, 0.5), quantile(delta, 0.95), quantile(delta, 1.0));
  return delta;
}

// A T1 mesh far finer than its sizes (γc = 1: edges ~1/40 of the smallest size). Thinning
// fits a small share of its faces; the field built from the thinned sources is the one built
// from a source per face, and the thinned sources are the same for one and two threads.
TEST(SourceGeneration, ThinningOnAFineInputKeepsTheField) {
  const PreparedMesh prepared =
      prepare_mesh(generate_t1_mesh({.seed = 5, .target_vertices = 40000}));
  const std::size_t faces = prepared.mesh.n_faces();
  SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.sizing.gamma_c = 1.0;
  o.threads = 2;
  o.thinning = 0.0;
  const GeneratedSources every = generate_mesh_sources(prepared, o);
  o.thinning = kDefaultSourceThinning;
  const GeneratedSources thinned = generate_mesh_sources(prepared, o);
  o.threads = 1;
  const GeneratedSources thinned_one = generate_mesh_sources(prepared, o);
  std::printf("T1 %zu faces: %zu fits without thinning, %zu with (%zu faces stood for)\n", faces,
              every.stats.fits, thinned.stats.fits, thinned.stats.thinned);
  EXPECT_EQ(every.stats.fits, faces);
  EXPECT_EQ(every.stats.thinned, 0u);
  EXPECT_LT(thinned.stats.fits, faces / 2);
  EXPECT_EQ(thinned.stats.fits + thinned.stats.thinned, faces);

  ASSERT_NO_FATAL_FAILURE(expect_same_sources(thinned_one, thinned));

  const std::vector<double> delta = field_difference(prepared, o.sizing, every, thinned);
  EXPECT_LE(quantile(delta, 0.5), 0.01);
  EXPECT_LE(quantile(delta, 0.95), 0.08);
  EXPECT_LE(quantile(delta, 1.0), 0.3);
}

// Sizes about as long as the input's edges (γc = 0.15 on an ~8 000-face T1): no fit stands for
// its neighbours, so every face keeps its fit and source.
TEST(SourceGeneration, ThinningLeavesACoarseInputAlone) {
  const PreparedMesh prepared =
      prepare_mesh(generate_t1_mesh({.seed = 3, .target_vertices = 4000}));
  const GeneratedSources g =
      generate_mesh_sources(prepared, SourceGenerationOptions::for_diagonal(prepared.diagonal));
  EXPECT_EQ(g.stats.thinned, 0u);
  EXPECT_EQ(g.stats.fits, prepared.mesh.n_faces());
}

// A 1 × 1 plate of 60 × 60 cells rippled `amplitude` high with a wavelength of 4 cells.
PolygonSoup rippled_plate(double amplitude) {
  constexpr int n = 60;
  PolygonSoup soup = testing::flat_grid_plate(n, 1.0 / n);
  const double k = 2 * M_PI * n / 4.0;
  for (auto& p : soup.points) p.z() = amplitude * std::sin(k * p.x()) * std::sin(k * p.y());
  return soup;
}

struct RippleSources {
  GeneratedSources tolerant, paper;  // with and without tolerance-scale fits
};

RippleSources ripple_sources(double amplitude, double chord_tolerance,
                             ReuseMode reuse = ReuseMode::kFaceOnly) {
  const PreparedMesh prepared = prepare_mesh(rippled_plate(amplitude));
  SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.sizing.gamma_c = 1.0;
  o.sizing.chord_tolerance = chord_tolerance;
  o.thinning = 0.0;  // a source per face on both sides
  o.reuse = reuse;
  RippleSources r;
  r.tolerant = generate_mesh_sources(prepared, o);
  o.wide_fit_layers = 0;
  r.paper = generate_mesh_sources(prepared, o);
  return r;
}

double median_smallest_size(const GeneratedSources& g) {
  std::vector<double> h;
  for (const auto& s : g.sources) {
    if (s.origin == SourceOrigin::kFaceCurvature) h.push_back(s.metric.sizes().minCoeff());
  }
  return quantile(h, 0.5);
}

// A ripple 1e-4 high under a chord tolerance of 1e-3: a few rings see its curvature (~0.9)
// and ask for small sizes that no distance calls for; the quadrics over 4 rings pass within
// half the tolerance and ask for larger ones.
TEST(SourceGeneration, TolerantFitsLookPastARippleBelowTheTolerance) {
  const RippleSources r = ripple_sources(1e-4, 1e-3);
  const double tolerant = median_smallest_size(r.tolerant), paper = median_smallest_size(r.paper);
  std::printf("ripple 1e-4: %zu of %zu fits wide; median smallest size %.4f (paper's rings %.4f)\n",
              r.tolerant.stats.wide_fits, r.tolerant.stats.fits, tolerant, paper);
  EXPECT_GT(r.tolerant.stats.wide_fits, r.tolerant.stats.fits / 2);
  EXPECT_EQ(r.paper.stats.wide_fits, 0u);
  EXPECT_GT(tolerant, 1.5 * paper);
}

// A ripple 2e-3 high is twice the tolerance: the paper's fits take it, no wider quadric passes,
// and the sources are the paper's, bit for bit. Without a chord tolerance the wider fits are off.
TEST(SourceGeneration, TolerantFitsKeepARippleAboveTheTolerance) {
  for (double tolerance : {1e-3, 0.0}) {
    const RippleSources r = ripple_sources(2e-3, tolerance);
    EXPECT_EQ(r.tolerant.stats.accepted_fits, r.tolerant.stats.fits) << tolerance;
    EXPECT_EQ(r.tolerant.stats.wide_fits, 0u) << tolerance;
    SCOPED_TRACE(tolerance);
    ASSERT_NO_FATAL_FAILURE(expect_same_sources(r.tolerant, r.paper));
  }
}

// Under thinning a tolerance-scale fit also stands for the later faces of its first two rings
// (its quadric passes all four rings within half the tolerance). A thinning share of 1e-6
// leaves the size rule nothing to stand for, so on the ripple below the tolerance the faces
// stood for are the wide fits' alone: most of them, and none with the paper's rings. The field
// built from the fewer sources is the one built from a source per face, and the sources are
// the same for one and two threads.
TEST(SourceGeneration, TolerantFitsStandForTheirRingsUnderThinning) {
  const PreparedMesh prepared = prepare_mesh(rippled_plate(1e-4));
  const std::size_t faces = prepared.mesh.n_faces();
  SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.sizing.gamma_c = 1.0;
  o.sizing.chord_tolerance = 1e-3;
  o.threads = 2;
  o.thinning = 0.0;
  const GeneratedSources every = generate_mesh_sources(prepared, o);
  o.thinning = 1e-6;
  const GeneratedSources thinned = generate_mesh_sources(prepared, o);
  o.threads = 1;
  const GeneratedSources thinned_one = generate_mesh_sources(prepared, o);
  o.wide_fit_layers = 0;
  const GeneratedSources paper_rings = generate_mesh_sources(prepared, o);
  std::printf("ripple 1e-4, %zu faces: %zu fits (%zu wide), %zu stood for; paper's rings %zu\n",
              faces, thinned.stats.fits, thinned.stats.wide_fits, thinned.stats.thinned,
              paper_rings.stats.thinned);
  EXPECT_LT(thinned.stats.fits, faces / 2);
  EXPECT_EQ(thinned.stats.fits + thinned.stats.thinned, faces);
  EXPECT_EQ(paper_rings.stats.thinned, 0u);
  ASSERT_NO_FATAL_FAILURE(expect_same_sources(thinned_one, thinned));

  const std::vector<double> delta = field_difference(prepared, o.sizing, every, thinned);
  EXPECT_LE(quantile(delta, 0.5), 0.01);
  EXPECT_LE(quantile(delta, 0.95), 0.08);
  EXPECT_LE(quantile(delta, 1.0), 0.3);
}

// The reuse modes with tolerance-scale fits. A wide fit is offered to the same rings as the
// paper's ("012": two), but its interior check counts the faces of all four rings as fitted, so
// a ring-2 face whose outer neighbours only the wide fit reached is served too: it lies well
// inside a quadric that passes every point within half the tolerance. The served faces get the
// wide fit's larger sizes. Above the tolerance the sources stay the paper's, bit for bit.
TEST(SourceGeneration, TolerantFitsServeTheirRingsInTheReuseModes) {
  const RippleSources below = ripple_sources(1e-4, 1e-3, ReuseMode::kTwoRings);
  std::printf(
      "ripple 1e-4, reuse 012: %zu fits (%zu wide), %zu reused, %zu refused; "
      "paper's rings %zu fits, %zu reused, %zu refused\n",
      below.tolerant.stats.fits, below.tolerant.stats.wide_fits, below.tolerant.stats.reused,
      below.tolerant.stats.reuse_refused, below.paper.stats.fits, below.paper.stats.reused,
      below.paper.stats.reuse_refused);
  EXPECT_GT(below.tolerant.stats.wide_fits, below.tolerant.stats.fits / 2);
  EXPECT_GT(below.tolerant.stats.reused, below.paper.stats.reused);
  EXPECT_LT(below.tolerant.stats.reuse_refused, below.paper.stats.reuse_refused);
  EXPECT_LT(below.tolerant.stats.fits, below.paper.stats.fits);
  EXPECT_GT(median_smallest_size(below.tolerant), 1.5 * median_smallest_size(below.paper));

  const RippleSources above = ripple_sources(2e-3, 1e-3, ReuseMode::kTwoRings);
  EXPECT_EQ(above.tolerant.stats.wide_fits, 0u);
  EXPECT_EQ(above.tolerant.stats.reused, above.paper.stats.reused);
  ASSERT_NO_FATAL_FAILURE(expect_same_sources(above.tolerant, above.paper));
}

TEST(SourceGeneration, RejectsBadParameters) {
  PreparedMesh prepared = prepare_mesh(testing::icosphere(1.0, 1));
  SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.sizing.h_min = 2 * o.sizing.h_max;
  EXPECT_THROW(generate_mesh_sources(prepared, o), InputError);
  o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.acceptance = std::nan("");
  EXPECT_THROW(generate_mesh_sources(prepared, o), InputError);
  o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.neighbourhood.min_points = 3;
  EXPECT_THROW(generate_mesh_sources(prepared, o), InputError);
  for (double thinning : {-0.1, 1.5, std::nan("")}) {
    o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
    o.thinning = thinning;
    EXPECT_THROW(generate_mesh_sources(prepared, o), InputError) << thinning;
    o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
    o.wide_fit_share = thinning;
    EXPECT_THROW(generate_mesh_sources(prepared, o), InputError) << thinning;
  }
  for (int layers : {-1, 33}) {
    o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
    o.wide_fit_layers = layers;
    EXPECT_THROW(generate_mesh_sources(prepared, o), InputError) << layers;
  }
}

}  // namespace
}  // namespace acsmesh
