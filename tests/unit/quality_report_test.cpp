// Quality report: Hausdorff distances on known pairs, α in identity and stretched metrics,
// metric length share on a grid, inverted triangles, determinism and the JSON keys.

#include "acsmesh/quality_report.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "acsmesh/triangle_bvh.hpp"
#include "acsmesh/triangle_quality.hpp"
#include "acsmesh/uniform_grid_control_space.hpp"
#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

TriMesh to_trimesh(const PolygonSoup& soup) {
  TriMesh m;
  for (const auto& p : soup.points) m.add_vertex({p.x(), p.y(), p.z()});
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    const auto c = soup.face(f);
    EXPECT_EQ(c.size(), 3u);
    m.add_face(OpenMesh::VertexHandle(c[0]), OpenMesh::VertexHandle(c[1]),
               OpenMesh::VertexHandle(c[2]));
  }
  return m;
}

// n×n squares of side s in z = 0, each cut by one diagonal.
TriMesh grid(int n, double s) {
  PolygonSoup soup;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) soup.points.emplace_back(s * i, s * j, 0);
  const auto id = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      soup.add_face(std::array<std::uint32_t, 3>{id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.add_face(std::array<std::uint32_t, 3>{id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return to_trimesh(soup);
}

QualityOptions few_samples() {
  QualityOptions o;
  o.hausdorff_samples = 20000;
  return o;
}

TEST(QualityReport, HausdorffToItselfIsZero) {
  const TriMesh m = to_trimesh(testing::icosphere(1.0, 3));
  const QualityReport r = measure_quality(m, m, nullptr, few_samples());
  EXPECT_LT(r.hausdorff, 1e-12);
  EXPECT_LT(r.mean_distance_forward, 1e-12);
  EXPECT_EQ(r.samples_forward, 20000 + m.n_vertices());
  EXPECT_EQ(r.samples_backward, 20000 + m.n_vertices());
  EXPECT_EQ(r.inverted_triangles, 0u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_TRUE(r.closed_manifold);
  EXPECT_EQ(r.triangles, m.n_faces());
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_FALSE(r.has_metric);
}

TEST(QualityReport, ScaledSphereIsOnePercentOfTheRadiusAway) {
  const double radius = 2.0;
  const PolygonSoup soup = testing::icosphere(radius, 4);
  PolygonSoup scaled = soup;
  for (auto& p : scaled.points) p *= 1.01;
  const TriMesh input = to_trimesh(soup), result = to_trimesh(scaled);
  const QualityReport r = measure_quality(result, input, nullptr, few_samples());
  const double diagonal = bounding_box(input).diagonal().norm();
  EXPECT_NEAR(r.diagonal, diagonal, 1e-12);
  const double expected = 0.01 * radius / diagonal;
  // Vertices are exactly 0.01 r apart; flat faces sit a little inside the sphere, so the
  // distances elsewhere are at most that and at least 0.01 r · cos(face radius).
  EXPECT_NEAR(r.hausdorff_forward, expected, 0.02 * expected);
  EXPECT_NEAR(r.hausdorff_backward, expected, 0.02 * expected);
  EXPECT_LE(r.hausdorff_forward, expected * (1 + 1e-9));
  EXPECT_GT(r.mean_distance_forward, 0.97 * expected);
  EXPECT_EQ(r.hausdorff, std::max(r.hausdorff_forward, r.hausdorff_backward));
}

TEST(QualityReport, HausdorffSeesAMissingPart) {
  // Removing a cap makes the backward distance (input to result) large, not the forward one.
  const TriMesh input = to_trimesh(testing::icosphere(1.0, 3));
  TriMesh result = input;
  for (auto f : result.faces()) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : result.fv_range(f)) c += to_eigen(result.point(v));
    if (c.z() / 3 > 0.8) result.delete_face(f, false);
  }
  result.garbage_collection();
  const QualityReport r = measure_quality(result, input, nullptr, few_samples());
  EXPECT_LT(r.hausdorff_forward, 1e-12);
  EXPECT_GT(r.hausdorff_backward, 0.1 / r.diagonal);
  EXPECT_FALSE(r.closed_manifold);
  EXPECT_GT(r.boundary_edges, 0u);
}

TEST(QualityReport, AlphaOfEquilateralAndStretchedTriangles) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0.5, std::sqrt(3.0) / 2, 0);
  EXPECT_NEAR(alpha_quality(a, b, c), 1.0, 1e-12);
  EXPECT_NEAR(metric_alpha_quality(Metric(), a, b, c), 1.0, 1e-12);
  // A metric asking for size 2 along x squeezes the triangle in metric space.
  const Metric stretch = Metric::from_sizes(2, 1, 1, Eigen::Matrix3d::Identity());
  EXPECT_LT(metric_alpha_quality(stretch, a, b, c), 0.9);
  // The same triangle stretched by 2 along x is equilateral again in that metric.
  const Eigen::Vector3d s(2, 1, 1);
  EXPECT_NEAR(
      metric_alpha_quality(stretch, a.cwiseProduct(s), b.cwiseProduct(s), c.cwiseProduct(s)), 1.0,
      1e-12);
  EXPECT_LT(alpha_quality(a.cwiseProduct(s), b.cwiseProduct(s), c.cwiseProduct(s)), 0.9);
  // Zero area gives 0, never NaN.
  EXPECT_EQ(alpha_quality(a, b, 2 * b), 0.0);
  EXPECT_EQ(alpha_quality(a, a, a), 0.0);
  const auto angles = triangle_angles(a, b, c);
  for (double x : angles) EXPECT_NEAR(x, std::numbers::pi / 3, 1e-12);
}

TEST(QualityReport, MetricLengthShareOnAGrid) {
  // Isotropic metric h everywhere (a control space without sources holds h_max).
  const double h = 0.1;
  ControlSpaceParameters params;
  params.h_max = h;
  params.h_min = 1e-3;
  const int n = 10;
  for (double s_over_h : {0.8, 1.2}) {
    const TriMesh m = grid(n, s_over_h * h);
    const UniformGridControlSpace cs(bounding_box(m), params, 4);
    const QualityReport r = measure_quality(m, m, &cs, few_samples());
    ASSERT_TRUE(r.has_metric);
    const std::size_t axis = 2 * n * (n + 1), diagonal = n * n;
    ASSERT_EQ(r.edges, axis + diagonal);
    EXPECT_NEAR(r.metric_length_min, s_over_h, 1e-9);
    EXPECT_NEAR(r.metric_length_max, s_over_h * std::sqrt(2.0), 1e-9);
    // Axis edges s/h and diagonals √2·s/h: at 0.8 both lie in [1/√2, √2], at 1.2 only the axes.
    const double expected = s_over_h < 1 ? 1.0 : double(axis) / double(axis + diagonal);
    EXPECT_NEAR(r.metric_length_share_in_range, expected, 1e-12);
    std::size_t total = 0;
    for (auto c : r.metric_length_histogram.counts) total += c;
    EXPECT_EQ(total, r.edges);
    // Right isosceles triangles: α = 4√3·(s²/2)/(4s²) = √3/2 in an isotropic metric.
    EXPECT_NEAR(r.alpha_min, std::sqrt(3.0) / 2, 1e-9);
    EXPECT_NEAR(r.min_angle_degrees, 45.0, 1e-9);
    EXPECT_EQ(r.share_angles_below_30, 0.0);
    EXPECT_FALSE(r.closed_manifold);
    EXPECT_EQ(r.boundary_edges, std::size_t(4 * n));
  }
}

TEST(QualityReport, InvertedTrianglesAreCounted) {
  // Every triangle of a sphere on its own vertices, every 7th reversed.
  const PolygonSoup sphere = testing::icosphere(1.0, 2);
  PolygonSoup split;
  std::size_t flipped = 0;
  for (std::size_t f = 0; f < sphere.num_faces(); ++f) {
    auto c = sphere.face(f);
    std::array<std::uint32_t, 3> t;
    for (int k = 0; k < 3; ++k) {
      split.points.push_back(sphere.points[c[k]]);
      t[k] = std::uint32_t(split.points.size() - 1);
    }
    if (f % 7 == 0) {
      std::swap(t[1], t[2]);
      ++flipped;
    }
    split.add_face(t);
  }
  const QualityReport r =
      measure_quality(to_trimesh(split), to_trimesh(sphere), nullptr, few_samples());
  EXPECT_EQ(r.inverted_triangles, flipped);
  EXPECT_LT(r.hausdorff, 1e-12);
}

TEST(QualityReport, AFoldedInputFacetDoesNotInvertTheSurfaceOverIt) {
  // Input: a unit square's lower triangle, and the upper one folded back over it (its far
  // corner pulled across the diagonal, just above z = 0), as in camelhead's folded slivers.
  PolygonSoup input;
  input.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.4, 0.4, 0.001}};
  input.add_face(std::array<std::uint32_t, 3>{0, 1, 2});
  input.add_face(std::array<std::uint32_t, 3>{1, 3, 2});
  // A small triangle facing up just above the fold: the folded facet is the nearest input
  // triangle and faces down, the surface around it faces up. The same triangle facing down
  // away from the fold, over the lower triangle only, is inverted.
  auto small_triangle = [](double x, double y, bool up) {
    PolygonSoup r;
    r.points = {{x, y, 0.01}, {x + 0.05, y, 0.01}, {x + 0.02, y + 0.05, 0.01}};
    r.add_face(up ? std::array<std::uint32_t, 3>{0, 1, 2} : std::array<std::uint32_t, 3>{0, 2, 1});
    return to_trimesh(r);
  };
  const TriMesh folded = to_trimesh(input);
  auto inverted = [&](const TriMesh& result) {
    return measure_quality(result, folded, nullptr, few_samples()).inverted_triangles;
  };
  EXPECT_EQ(inverted(small_triangle(0.40, 0.40, true)), 0u);
  EXPECT_EQ(inverted(small_triangle(0.05, 0.05, true)), 0u);
  EXPECT_EQ(inverted(small_triangle(0.05, 0.05, false)), 1u);
}

TEST(QualityReport, DegenerateTrianglesAreCounted) {
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  soup.add_face(std::array<std::uint32_t, 3>{0, 1, 2});
  soup.add_face(std::array<std::uint32_t, 3>{3, 4, 5});  // collinear
  const TriMesh m = to_trimesh(soup);
  const QualityReport r = measure_quality(m, m, nullptr, few_samples());
  EXPECT_EQ(r.degenerate_triangles, 1u);
  EXPECT_EQ(r.alpha_min, 0.0);
  EXPECT_TRUE(std::isfinite(r.hausdorff));
}

TEST(QualityReport, SameFiguresForAnyThreadCount) {
  const TriMesh input = to_trimesh(testing::icosphere(1.0, 3));
  const TriMesh result = to_trimesh(testing::icosphere(1.02, 2, 0.3));
  const QualityReport many = measure_quality(result, input, nullptr, few_samples());
  QualityReport one;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = measure_quality(result, input, nullptr, few_samples());
  }
  EXPECT_EQ(many.hausdorff_forward, one.hausdorff_forward);
  EXPECT_EQ(many.hausdorff_backward, one.hausdorff_backward);
  EXPECT_EQ(many.mean_distance_forward, one.mean_distance_forward);
  EXPECT_EQ(many.mean_distance_backward, one.mean_distance_backward);
  // Another seed samples other points.
  QualityOptions other = few_samples();
  other.seed = 2;
  EXPECT_NE(measure_quality(result, input, nullptr, other).mean_distance_forward,
            many.mean_distance_forward);
}

// The pipeline measures against its reference's BVH of the input rather than a mesh triangulated
// again: the figures must be those of the mesh.
TEST(QualityReport, AnInputGivenAsItsBvhGivesTheFiguresOfItsMesh) {
  const TriMesh input = to_trimesh(testing::icosphere(1.0, 3, 0.2));
  const TriMesh result = to_trimesh(testing::icosphere(1.01, 2, 0.3));
  const QualityReport from_mesh = measure_quality(result, input, nullptr, few_samples());
  const QualityReport from_bvh =
      measure_quality(result, TriangleBvh(input), nullptr, few_samples());
  EXPECT_GT(from_mesh.hausdorff_backward, 0.0);
  EXPECT_EQ(from_bvh.hausdorff_forward, from_mesh.hausdorff_forward);
  EXPECT_EQ(from_bvh.hausdorff_backward, from_mesh.hausdorff_backward);
  EXPECT_EQ(from_bvh.mean_distance_forward, from_mesh.mean_distance_forward);
  EXPECT_EQ(from_bvh.mean_distance_backward, from_mesh.mean_distance_backward);
  EXPECT_EQ(from_bvh.samples_backward, from_mesh.samples_backward);
  EXPECT_EQ(from_bvh.diagonal, from_mesh.diagonal);
  EXPECT_EQ(from_bvh.inverted_triangles, from_mesh.inverted_triangles);
}

TEST(QualityReport, ProgressRisesToOneAndMayStopTheSampling) {
  const TriMesh input = to_trimesh(testing::icosphere(1.0, 3));
  const TriMesh result = to_trimesh(testing::icosphere(1.02, 2, 0.3));
  QualityOptions o;
  o.hausdorff_samples = 200000;  // several blocks per direction
  std::vector<double> seen;
  o.on_progress = [&](double f) { seen.push_back(f); };
  const QualityReport watched = measure_quality(result, input, nullptr, o);
  ASSERT_GT(seen.size(), 4u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_GT(seen.front(), 0.0);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  o.on_progress = {};  // watching does not change the figures
  EXPECT_EQ(measure_quality(result, input, nullptr, o).hausdorff, watched.hausdorff);

  struct Stop {};
  int calls = 0;
  o.on_progress = [&](double) {
    if (++calls == 2) throw Stop{};
  };
  EXPECT_THROW(measure_quality(result, input, nullptr, o), Stop);
  EXPECT_EQ(calls, 2);  // stopped at the second block, not after all of them
}

TEST(QualityReport, JsonAndText) {
  const TriMesh m = grid(4, 0.1);
  ControlSpaceParameters params;
  params.h_max = 0.1;
  params.h_min = 1e-3;
  const UniformGridControlSpace cs(bounding_box(m), params, 4);
  QualityReport r = measure_quality(m, m, &cs, few_samples());
  r.stage_seconds = {{"read", 0.5}, {"remesh", 1.5}};
  r.sharp_edges_input = 12;
  r.sharp_edges_output_kept = 11;
  const auto j = nlohmann::json::parse(to_json(r));
  EXPECT_EQ(j["triangles"], r.triangles);
  EXPECT_EQ(j["metric_length"]["share_in_range"].get<double>(), r.metric_length_share_in_range);
  EXPECT_EQ(j["metric_length"]["histogram"]["counts"].size(),
            j["metric_length"]["histogram"]["edges"].size());
  EXPECT_TRUE(j["alpha"]["in_metric"].get<bool>());
  EXPECT_EQ(j["hausdorff"]["samples_forward"], r.samples_forward);
  EXPECT_EQ(j["features"]["sharp_edges_output_kept"], 11);
  EXPECT_EQ(j["stage_seconds"]["remesh"], 1.5);
  const std::string text = to_text(r);
  EXPECT_NE(text.find("hausdorff"), std::string::npos);
  EXPECT_NE(text.find("11 / 12"), std::string::npos);
  // Without a control space the metric block is null and α is Euclidean.
  const auto k = nlohmann::json::parse(to_json(measure_quality(m, m, nullptr, few_samples())));
  EXPECT_TRUE(k["metric_length"].is_null());
  EXPECT_FALSE(k["alpha"]["in_metric"].get<bool>());
  // No tolerance asked for: nothing to be within.
  EXPECT_TRUE(j["hausdorff"]["requested"].is_null());
  EXPECT_TRUE(j["hausdorff"]["within_requested"].is_null());
  EXPECT_EQ(text.find("requested"), std::string::npos);
}

// A tolerance asked for is reported with whether the sampled distance kept within it.
TEST(QualityReport, SaysWhetherTheRequestedToleranceWasKept) {
  QualityReport r;
  r.hausdorff = 1.5e-3;
  r.hausdorff_requested = 1e-3;
  auto j = nlohmann::json::parse(to_json(r));
  EXPECT_EQ(j["hausdorff"]["requested"].get<double>(), 1e-3);
  EXPECT_FALSE(j["hausdorff"]["within_requested"].get<bool>());
  EXPECT_NE(to_text(r).find("requested 1.000e-03: NOT within"), std::string::npos);
  r.hausdorff = 1e-3;  // at the tolerance is within it
  j = nlohmann::json::parse(to_json(r));
  EXPECT_TRUE(j["hausdorff"]["within_requested"].get<bool>());
  EXPECT_NE(to_text(r).find("requested 1.000e-03: within"), std::string::npos);
}

}  // namespace
}  // namespace acsmesh
