// The remeshing loop: lengths reach the metric, the surface and its features are kept, the
// result is a valid manifold and it does not depend on the thread count.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "acsmesh/cube_mesh_generator.hpp"
#include "acsmesh/input_error.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/quality_report.hpp"
#include "prep_test_support.hpp"
#include "remesh_test_support.hpp"
#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

using testing::boundary_loops;
using testing::euler_characteristic;

std::size_t count_flag(const std::vector<std::uint8_t>& flags, std::uint8_t bit) {
  std::size_t n = 0;
  for (auto f : flags) n += (f & bit) ? 1 : 0;
  return n;
}

// Total length of the output edges carrying any of the bits.
double flagged_length(const TriMesh& m, const std::vector<std::uint8_t>& flags, std::uint8_t bits) {
  double sum = 0;
  for (auto e : m.edges()) {
    if (flags[e.idx()] & bits) sum += m.calc_edge_length(e);
  }
  return sum;
}

TEST(RemeshLoop, SphereReachesUniformSizeAndStaysOnTheSphere) {
  const double r = 1.0, h = 0.15;
  // Level 4 input (edges ~0.08, jittered), coarsened and equalised to h.
  auto p = testing::uniform_pipeline(testing::icosphere(r, 4, 0.3), h);
  const RemeshResult out = testing::run_remesh(p);
  const TriMesh& m = out.mesh;
  EXPECT_GT(out.stats.collapses, 0u);
  EXPECT_GE(testing::share_in_range(m, *p.cs), 0.9);
  EXPECT_GE(testing::min_alpha(m, *p.cs, *p.reference), 0.2);
  EXPECT_LE(testing::share_small_angles(m), 0.02);
  EXPECT_EQ(boundary_loops(m), 0);
  EXPECT_EQ(euler_characteristic(m), 2);
  // On the sphere within the input facets' own sagitta (≈ 1e-3 at level 4).
  for (auto v : m.vertices()) EXPECT_NEAR(m.point(v).norm(), r, 2e-3 * r);
  // The output's face normals (computed at the end only) are its unit outward normals.
  ASSERT_TRUE(m.has_face_normals());
  for (auto f : m.faces()) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (auto v : m.fv_range(f)) centroid += to_eigen(m.point(v)) / 3.0;
    EXPECT_GT(to_eigen(m.normal(f)).dot(centroid.normalized()), 0.95);
    EXPECT_NEAR(to_eigen(m.normal(f)).norm(), 1.0, 1e-12);
  }
  // About the number of triangles an ideal size-h mesh of the sphere has.
  const double ideal = 4 * M_PI * r * r / (std::sqrt(3.0) / 4 * h * h);
  EXPECT_GT(m.n_faces(), 0.5 * ideal);
  EXPECT_LT(m.n_faces(), 2.0 * ideal);
}

TEST(RemeshLoop, CoarseSphereIsRefinedToUniformSize) {
  const double r = 1.0, h = 0.1;
  // Level 2 input (edges ~0.3): every edge is split at least once.
  auto p = testing::uniform_pipeline(testing::icosphere(r, 2, 0.0), h);
  const RemeshResult out = testing::run_remesh(p);
  const TriMesh& m = out.mesh;
  EXPECT_GT(out.stats.splits, p.triangles.mesh.n_edges());
  EXPECT_GE(testing::share_in_range(m, *p.cs), 0.9);
  EXPECT_GE(testing::min_alpha(m, *p.cs, *p.reference), 0.2);
  EXPECT_EQ(boundary_loops(m), 0);
  EXPECT_EQ(euler_characteristic(m), 2);
  const double ideal = 4 * M_PI * r * r / (std::sqrt(3.0) / 4 * h * h);
  EXPECT_GT(m.n_faces(), 0.5 * ideal);
  EXPECT_LT(m.n_faces(), 2.0 * ideal);
}

TEST(RemeshLoop, CubeKeepsEdgesCornersAndPlanarFaces) {
  auto p = testing::uniform_pipeline(testing::make_cube(), 0.12);
  const RemeshResult out = testing::run_remesh(p);
  const TriMesh& m = out.mesh;
  EXPECT_EQ(boundary_loops(m), 0);
  EXPECT_EQ(euler_characteristic(m), 2);
  EXPECT_EQ(count_flag(out.vertex_flags, kVertexCorner), 8u);
  // Every corner of the cube is still a vertex, flagged as corner.
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    bool found = false;
    for (auto v : m.vertices()) {
      if ((to_eigen(m.point(v)) - c).norm() == 0) {
        found = true;
        EXPECT_TRUE(out.vertex_flags[v.idx()] & kVertexCorner);
      }
    }
    EXPECT_TRUE(found) << "corner " << c.transpose();
  }
  // The 12 unit edges are covered by sharp output edges lying on them.
  EXPECT_NEAR(flagged_length(m, out.edge_flags, kEdgeSharp), 12.0, 1e-9);
  for (auto e : m.edges()) {
    if (!(out.edge_flags[e.idx()] & kEdgeSharp)) continue;
    const auto h = m.halfedge_handle(e, 0);
    const Eigen::Vector3d a = to_eigen(m.point(m.from_vertex_handle(h)));
    const Eigen::Vector3d b = to_eigen(m.point(m.to_vertex_handle(h)));
    int on_faces = 0;  // a cube edge lies on two of the face planes
    for (int k = 0; k < 3; ++k) {
      on_faces +=
          (std::abs(a[k]) < 1e-12 || std::abs(a[k] - 1) < 1e-12) && std::abs(b[k] - a[k]) < 1e-12;
    }
    EXPECT_EQ(on_faces, 2);
  }
  // Planar faces: every triangle lies in one face plane of the cube.
  for (auto f : m.faces()) {
    int planes = 0;
    for (int k = 0; k < 3; ++k) {
      for (double side : {0.0, 1.0}) {
        bool all = true;
        for (auto v : m.fv_range(f)) all &= std::abs(m.point(v)[k] - side) < 1e-12;
        planes += all ? 1 : 0;
      }
    }
    EXPECT_EQ(planes, 1);
  }
  EXPECT_GE(testing::share_in_range(m, *p.cs), 0.9);
  EXPECT_GE(testing::min_alpha(m, *p.cs, *p.reference), 0.2);
}

// Paper Figs. 6-7: the same cube from a coarse and from a fine polygonal input gives about the
// same mesh. Each side has metric length 1/h = 2.9. Without thinning the collapse sweep left
// 7 of the coarse cube's sides with 4 edges of 0.72 (42 sharp edges, 136 triangles against
// the fine cube's 108 in the CLI); with it every side has at most 3.
TEST(RemeshLoop, CubeSidesEndWithTheirRoundedMetricLengthFromCoarseAndFineInputs) {
  const double h = 0.2 * std::sqrt(3.0);  // the docs' h_max = 0.2·D
  std::vector<std::size_t> faces;
  for (std::size_t cells : {21u, 54u}) {
    auto p = testing::uniform_pipeline(generate_cube_mesh({.cells = cells}), h);
    const RemeshResult out = testing::run_remesh(p);
    EXPECT_LE(count_flag(out.edge_flags, kEdgeSharp), 12u * 3) << cells << " cells";
    EXPECT_EQ(count_flag(out.vertex_flags, kVertexCorner), 8u) << cells << " cells";
    faces.push_back(out.mesh.n_faces());
  }
  const double larger = static_cast<double>(std::max(faces[0], faces[1]));
  EXPECT_LE(std::abs(static_cast<double>(faces[0]) - static_cast<double>(faces[1])), 0.1 * larger);
}

TEST(RemeshLoop, FandiskKeepsItsFeaturesAndStaysClosed) {
  auto p = testing::curvature_pipeline(read_mesh_file(testing::data_path("fandisk.off")));
  const RemeshResult out = testing::run_remesh(p);
  const TriMesh& m = out.mesh;
  EXPECT_EQ(boundary_loops(m), 0);
  EXPECT_EQ(euler_characteristic(m), euler_characteristic(p.prepared.mesh));
  // Corners are kept in place.
  std::size_t corners = 0;
  for (auto v : p.prepared.mesh.vertices()) {
    if (!p.prepared.is_corner(v)) continue;
    ++corners;
    bool found = false;
    for (auto w : m.vertices()) {
      found |=
          (out.vertex_flags[w.idx()] & kVertexCorner) && m.point(w) == p.prepared.mesh.point(v);
    }
    EXPECT_TRUE(found) << "corner " << v.idx();
  }
  EXPECT_EQ(count_flag(out.vertex_flags, kVertexCorner), corners);
  // The feature lines keep their length (they are resampled, not cut or moved off).
  double input_length = 0;
  for (auto e : p.prepared.mesh.edges()) {
    if (p.prepared.is_feature_edge(e)) input_length += p.prepared.mesh.calc_edge_length(e);
  }
  const double output_length = flagged_length(m, out.edge_flags, kEdgeSharp | kEdgeBoundary);
  EXPECT_NEAR(output_length, input_length, 0.01 * input_length);
  EXPECT_GE(testing::share_in_range(m, *p.cs), 0.9);
  EXPECT_GE(testing::min_alpha(m, *p.cs, *p.reference), 0.2);
  EXPECT_LE(testing::share_small_angles(m), 0.02);
  EXPECT_LE(testing::max_distance_to_input(m, *p.reference), 0.002 * p.prepared.diagonal);
}

TEST(RemeshLoop, CamelheadKeepsItsBoundaryLoops) {
  auto p = testing::curvature_pipeline(read_mesh_file(testing::data_path("camelhead.off")));
  const int loops = boundary_loops(p.prepared.mesh);
  ASSERT_GT(loops, 0);
  const RemeshResult out = testing::run_remesh(p);
  EXPECT_EQ(boundary_loops(out.mesh), loops);
  EXPECT_EQ(euler_characteristic(out.mesh), euler_characteristic(p.prepared.mesh));
  EXPECT_GE(testing::share_in_range(out.mesh, *p.cs), 0.9);
  // Known gap (docs/remeshing.md): a few tens of triangles of α < 0.2 remain at the lip of the
  // camel's mouth, where the input is a sliver bevel; none is inverted. Inverted as the quality
  // report counts it (docs/quality.md): camelhead has folded input slivers (facet 10756 at
  // vertex 901 faces against all its neighbours) over which the nearest facet alone would count
  // a triangle that follows the surface.
  QualityOptions few_samples;
  few_samples.hausdorff_samples = 1000;
  EXPECT_EQ(measure_quality(out.mesh, p.triangles.mesh, p.cs.get(), few_samples).inverted_triangles,
            0u);
  std::size_t low = 0;
  testing::min_alpha(out.mesh, *p.cs, *p.reference, 0.2, &low);
  EXPECT_LE(low, out.mesh.n_faces() / 1000);
  EXPECT_LE(testing::share_small_angles(out.mesh), 0.02);
  EXPECT_LE(testing::max_distance_to_input(out.mesh, *p.reference), 0.002 * p.prepared.diagonal);
}

// A flat 1×1 plate whose boundary turns by 50° (not a corner) at a tip pulled out of its bottom
// side; at size 0.2 collapses and smoothing used to slide the tip away and cut it by ~0.02.
TEST(RemeshLoop, BoundaryTurnBelowTheCornerAngleIsNotCut) {
  const int n = 20;
  const double tip = 0.05 * std::tan(25.0 * M_PI / 180.0);
  PolygonSoup soup = testing::flat_grid_plate(n, 0.05);
  soup.points[n / 2].y() = -tip;  // point (n/2, 0)
  auto p = testing::uniform_pipeline(std::move(soup), 0.2);
  const RemeshParameters params;
  const RemeshResult out = testing::run_remesh(p, params);
  const TriMesh& m = out.mesh;
  EXPECT_GT(out.stats.collapses, 0u);
  EXPECT_EQ(boundary_loops(m), 1);
  const Eigen::Vector3d q(0.5, -tip, 0.0);
  double nearest = 1e9;
  for (auto e : m.edges()) {
    if (!m.is_boundary(e)) continue;
    const auto h = m.halfedge_handle(e, 0);
    const Eigen::Vector3d a = to_eigen(m.point(m.from_vertex_handle(h)));
    const Eigen::Vector3d b = to_eigen(m.point(m.to_vertex_handle(h)));
    const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (a + t * (b - a) - q).norm());
  }
  EXPECT_LE(nearest, params.feature_chord_relative * p.prepared.diagonal * 1.0001);
}

TEST(RemeshLoop, SameOutputForOneAndTwoThreads) {
  auto run = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    auto p = testing::curvature_pipeline(read_mesh_file(testing::data_path("fandisk.off")));
    return testing::run_remesh(p);
  };
  const RemeshResult a = run(1), b = run(2), c = run(2);
  for (const RemeshResult* o : {&b, &c}) {
    ASSERT_EQ(a.mesh.n_vertices(), o->mesh.n_vertices());
    ASSERT_EQ(a.mesh.n_faces(), o->mesh.n_faces());
    for (auto v : a.mesh.vertices()) {
      ASSERT_EQ(a.mesh.point(v), o->mesh.point(v)) << "vertex " << v.idx();
    }
    for (auto f : a.mesh.faces()) {
      auto ia = a.mesh.cfv_iter(f);
      auto ib = o->mesh.cfv_iter(f);
      for (int k = 0; k < 3; ++k, ++ia, ++ib) ASSERT_EQ(ia->idx(), ib->idx());
    }
    EXPECT_EQ(a.edge_flags, o->edge_flags);
  }
}

TEST(RemeshLoop, CancelledByProgressCallback) {
  auto p = testing::uniform_pipeline(testing::icosphere(1.0, 1), 0.2);
  int calls = 0;
  EXPECT_THROW(remesh(p.triangles, *p.reference, *p.cs, {},
                      [&](double f) {
                        EXPECT_GE(f, 0.0);
                        EXPECT_LE(f, 1.0);
                        return ++calls < 2;
                      }),
               RemeshCancelled);
  EXPECT_EQ(calls, 2);
}

TEST(RemeshLoop, InvalidParametersAreRejected) {
  RemeshParameters bad;
  bad.collapse_length = 1.0;  // above half the split length: split edges would collapse again
  EXPECT_THROW(bad.validate(), InputError);
  RemeshParameters angle;
  angle.max_normal_angle_degrees = 120;
  EXPECT_THROW(angle.validate(), InputError);
  RemeshParameters steps;
  steps.first_pass_smoothing_steps = -1;
  EXPECT_THROW(steps.validate(), InputError);
  steps.first_pass_smoothing_steps = 2;
  steps.smoothing_steps = 101;
  EXPECT_THROW(steps.validate(), InputError);
  EXPECT_NO_THROW(RemeshParameters{}.validate());
}

// The first pass takes first_pass_smoothing_steps, the later ones smoothing_steps: with none in
// the first and one pass, nothing is smoothed; a second pass of one step moves vertices.
TEST(RemeshLoop, FirstPassTakesItsOwnSmoothingSteps) {
  auto p = testing::uniform_pipeline(testing::icosphere(1.0, 3, 0.3), 0.2);
  RemeshParameters params;
  params.first_pass_smoothing_steps = 0;
  params.smoothing_steps = 1;
  params.max_passes = 1;
  EXPECT_EQ(testing::run_remesh(p, params).stats.smoothing_moves, 0u);
  params.max_passes = 2;
  const RemeshResult two = testing::run_remesh(p, params);
  ASSERT_EQ(two.stats.passes, 2u);
  EXPECT_GT(two.stats.smoothing_moves, 0u);
  params.first_pass_smoothing_steps = 1;
  params.max_passes = 1;
  EXPECT_GT(testing::run_remesh(p, params).stats.smoothing_moves, 0u);
}

}  // namespace
}  // namespace acsmesh
