// Reference geometry: patch projections stay on the surface they approximate, curves follow
// the feature chains between corners.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include "acsmesh/reference_geometry.hpp"
#include "acsmesh/triangle_bvh.hpp"
#include "prep_test_support.hpp"
#include "remesh/reference_data.hpp"
#include "remesh_test_support.hpp"
#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

TEST(RemeshReference, SphereProjectionsLandNearTheSphere) {
  const double r = 1.0;
  // Level 4: the facets' sagitta (~7e-4) is within the patches' deviation bound 5e-4·D.
  auto p = testing::uniform_pipeline(testing::icosphere(r, 4), 0.1);
  const ReferenceGeometry& ref = *p.reference;
  EXPECT_EQ(ref.stats().curves, 0u);
  EXPECT_GT(ref.stats().patches_fitted, ref.stats().patches * 9 / 10);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::size_t on_patch = 0;
  double worst_patch = 0, worst_triangles = 0;
  for (int i = 0; i < 500; ++i) {
    Eigen::Vector3d dir(g(rng), g(rng), g(rng));
    dir.normalize();
    const Eigen::Vector3d q = dir * (r * 1.02);
    const SurfaceProjection s = ref.project_to_surface(q);
    ASSERT_NE(s.triangle, kNoTriangle);
    EXPECT_NEAR(s.normal.norm(), 1.0, 1e-9);
    EXPECT_GT(s.normal.dot(dir), 0.9);
    const SurfaceProjection c = ref.closest_on_input(q);
    worst_triangles = std::max(worst_triangles, std::abs(c.point.norm() - r));
    if (s.on_patch) {
      ++on_patch;
      worst_patch = std::max(worst_patch, std::abs(s.point.norm() - r));
    }
    // Never farther from the input than the deviation bound.
    EXPECT_LE((s.point - c.point).norm(), 5e-4 * p.prepared.diagonal + 1e-12);
  }
  EXPECT_GT(on_patch, 400u);
  // The quadric patches are closer to the true sphere than the flat input triangles.
  EXPECT_LT(worst_patch, worst_triangles);
}

TEST(RemeshReference, NeighbouringPolygonsShareAPatch) {
  auto p = testing::uniform_pipeline(testing::icosphere(1.0, 4), 0.1);
  const ReferenceGeometry& ref = *p.reference;
  const std::size_t polygons = p.prepared.mesh.n_faces();
  // A seed claims at most the nine triangles one and two edges away, and the greedy order
  // leaves some of them to others.
  EXPECT_GE(ref.stats().patches, polygons / 10);
  EXPECT_LT(ref.stats().patches, polygons / 3);
  EXPECT_GT(ref.stats().patches_fitted, ref.stats().patches * 9 / 10);
}

TEST(RemeshReference, NoPatchSpansASharpEdge) {
  // The cube's six faces meet only across sharp edges: six patches, each as flat as its face.
  auto p = testing::uniform_pipeline(testing::make_cube(), 0.2);
  const ReferenceGeometry& ref = *p.reference;
  EXPECT_EQ(ref.stats().patches, 6u);
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {0.0, 1.0}) {
      Eigen::Vector3d q(0.52, 0.47, 0.51);
      q[axis] = side + (side > 0 ? 0.01 : -0.01);
      const SurfaceProjection s = ref.project_to_surface(q);
      ASSERT_NE(s.triangle, kNoTriangle);
      EXPECT_NEAR(s.point[axis], side, 1e-9);
      EXPECT_NEAR(std::abs(s.normal[axis]), 1.0, 1e-9);
    }
  }
}

TEST(RemeshReference, LocalSearchFromAHintMatchesTheGlobalSearch) {
  auto p = testing::uniform_pipeline(testing::icosphere(1.0, 3, 0.2), 0.1);
  const ReferenceGeometry& ref = *p.reference;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::uint32_t> tri(0, ref.triangle_count() - 1);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < 300; ++i) {
    Eigen::Vector3d q(g(rng), g(rng), g(rng));
    q = q.normalized() * 0.99;
    const SurfaceProjection global = ref.closest_on_input(q);
    const SurfaceProjection local = ref.closest_on_input(q, tri(rng));
    EXPECT_NEAR((local.point - q).norm(), (global.point - q).norm(), 1e-12);
  }
}

// near_input stops at the first triangle within the tolerance; its answer must still be the
// one the full descent gives, also at tolerances right at the found distance, and the triangle
// it reports (the next walk's hint) must be one within the tolerance.
TEST(RemeshReference, NearInputAgreesWithTheClosestPoint) {
  auto p = testing::uniform_pipeline(testing::icosphere(1.0, 3, 0.2), 0.1);
  const ReferenceGeometry& ref = *p.reference;
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::uint32_t> tri(0, ref.triangle_count() - 1);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> radius(0.9, 1.1);
  for (int i = 0; i < 300; ++i) {
    Eigen::Vector3d q(g(rng), g(rng), g(rng));
    q = q.normalized() * radius(rng);
    const std::uint32_t hint = i % 3 == 0 ? kNoTriangle : tri(rng);
    const double d = (ref.closest_on_input(q, hint).point - q).norm();
    for (double tol : {0.5 * d, d, std::nextafter(d, 0.0), 1.5 * d, 1e-3, 0.05}) {
      std::uint32_t found = kNoTriangle;
      const bool near = ref.near_input(q, tol, hint, &found);
      EXPECT_EQ(near, d <= tol) << "point " << i << " tolerance " << tol;
      if (!near) continue;
      const TriangleBvh& input = ref.input_triangles();
      ASSERT_LT(found, input.triangle_count()) << "point " << i;
      const auto& t = input.triangle(found);
      const SurfacePoint on = closest_point_on_triangle(q, input.points()[t[0]],
                                                        input.points()[t[1]], input.points()[t[2]]);
      EXPECT_LE(std::sqrt(on.squared_distance), tol) << "point " << i << " tolerance " << tol;
    }
  }
}

TEST(RemeshReference, CubeHasTwelveStraightCurves) {
  auto p = testing::uniform_pipeline(testing::make_cube(), 0.2);
  const ReferenceGeometry& ref = *p.reference;
  ASSERT_EQ(ref.curve_count(), 12u);
  for (std::uint32_t c = 0; c < 12; ++c) {
    EXPECT_FALSE(ref.curve_is_closed(c));
    const auto& vs = ref.curve_vertices(c);
    ASSERT_EQ(vs.size(), 2u);  // corner to corner
    const Eigen::Vector3d a = to_eigen(p.triangles.mesh.point(OpenMesh::VertexHandle(vs[0])));
    const Eigen::Vector3d b = to_eigen(p.triangles.mesh.point(OpenMesh::VertexHandle(vs[1])));
    // A point off the edge projects onto the segment.
    const Eigen::Vector3d q = 0.3 * a + 0.7 * b + Eigen::Vector3d(0.05, -0.04, 0.03);
    const CurveProjection cp = ref.project_to_curve(c, q);
    const double t = (cp.point - a).dot(b - a) / (b - a).squaredNorm();
    EXPECT_NEAR((a + t * (b - a) - cp.point).norm(), 0.0, 1e-12);
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 1.0);
    EXPECT_NEAR(std::abs(cp.tangent.dot((b - a).normalized())), 1.0, 1e-9);
  }
  // Every feature edge of the triangulation has a curve; diagonals have none.
  std::size_t feature = 0;
  for (auto e : p.triangles.mesh.edges()) {
    const bool is_feature = (p.triangles.edge_flags[e.idx()] & (kEdgeBoundary | kEdgeSharp)) != 0;
    EXPECT_EQ(ref.curve_of_input_edge(e) != kNoCurve, is_feature);
    feature += is_feature ? 1 : 0;
  }
  EXPECT_EQ(feature, 12u);
}

TEST(RemeshReference, CircularBoundaryIsOneClosedCurveFollowedByTheFit) {
  // Open hemisphere: the equator is one closed boundary loop without corners.
  const double r = 1.0;
  auto p = testing::uniform_pipeline(testing::hemisphere(r, 48, 8), 0.1);
  // The 48-gon's sagitta (2.1e-3) exceeds the default deviation bound (5e-4·D = 1.5e-3): the
  // default falls back to the polyline, a looser bound lets the fit follow the circle.
  for (int i = 0; i < 50; ++i) {
    const double a = 2 * M_PI * (i + 0.5) / 50;
    const CurveProjection c = p.reference->project_to_curve(0, {std::cos(a), std::sin(a), 0.1});
    const CurveProjection polyline = p.reference->project_to_curve(0, c.point);
    EXPECT_LE((c.point - polyline.point).norm(), 5e-4 * p.prepared.diagonal + 1e-12);
  }
  ReferenceOptions loose;
  loose.max_deviation_relative = 0.01;
  const ReferenceGeometry ref(p.prepared, p.triangles, *p.cs, loose);
  ASSERT_EQ(ref.curve_count(), 1u);
  EXPECT_TRUE(ref.curve_is_closed(0));
  std::size_t on_fit = 0;
  double worst_fit = 0, worst_polyline = 0;
  for (int i = 0; i < 200; ++i) {
    const double a = 2 * M_PI * (i + 0.37) / 200;
    const Eigen::Vector3d q(1.01 * std::cos(a), 1.01 * std::sin(a), 0.0);
    const CurveProjection c = ref.project_to_curve(0, q);
    const double err = std::abs(Eigen::Vector2d(c.point.x(), c.point.y()).norm() - r);
    if (c.on_fit) {
      ++on_fit;
      worst_fit = std::max(worst_fit, err);
    } else {
      worst_polyline = std::max(worst_polyline, err);
    }
    EXPECT_NEAR(c.point.z(), 0.0, 1e-9);
  }
  EXPECT_GT(on_fit, 150u);
  // The chord sagitta of a 48-gon of radius 1 is 1 − cos(π/48) ≈ 2.1e-3; the fit does better.
  EXPECT_LT(worst_fit, 1 - std::cos(M_PI / 48));
}

// The pipeline fits the patches, then frees the prepared mesh before the reference is completed
// from the triangles: a reference whose prepared mesh was destroyed then must answer exactly as
// one built with it alive (under ASan, any later read of it would fail).
TEST(RemeshReference, ThePreparedMeshMayBeFreedOnceThePatchesAreFitted) {
  auto p = testing::uniform_pipeline(testing::icosphere(1.0, 3, 0.2), 0.1);
  auto prepared = std::make_unique<PreparedMesh>(p.prepared);
  ReferencePatches patches(*prepared, *p.cs);
  prepared.reset();
  const ReferenceGeometry freed(std::move(patches), p.triangles);
  EXPECT_THROW(ReferenceGeometry(std::move(patches), p.triangles), std::invalid_argument);
  const ReferenceGeometry& kept = *p.reference;
  EXPECT_EQ(freed.stats().patches, kept.stats().patches);
  EXPECT_EQ(freed.stats().patches_fitted, kept.stats().patches_fitted);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::uniform_int_distribution<std::uint32_t> tri(0, kept.triangle_count() - 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d q = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized() * 1.05;
    const std::uint32_t hint = i % 2 ? kNoTriangle : tri(rng);
    const SurfaceProjection a = freed.project_to_surface(q, hint);
    const SurfaceProjection b = kept.project_to_surface(q, hint);
    EXPECT_EQ(a.point, b.point) << "point " << i;
    EXPECT_EQ(a.triangle, b.triangle) << "point " << i;
    EXPECT_EQ(a.on_patch, b.on_patch) << "point " << i;
  }
}

TEST(RemeshReference, FacetNormalsAreTheOutwardUnitNormalsOfTheInputTriangles) {
  // Normals are computed from the corners on each call (none are stored): on a sphere each
  // must be unit length, point outward and be the normal of the triangle's own plane.
  auto p = testing::uniform_pipeline(testing::icosphere(1.0, 3), 0.1);
  const ReferenceGeometry& ref = *p.reference;
  const TriangleBvh& input = ref.input_triangles();
  ASSERT_EQ(input.triangle_count(), ref.triangle_count());
  for (std::uint32_t t = 0; t < ref.triangle_count(); ++t) {
    const auto& c = input.triangle(t);
    const Eigen::Vector3d a = input.point(c[0]), b = input.point(c[1]), d = input.point(c[2]);
    const Eigen::Vector3d n = ref.triangle_normal(t);
    ASSERT_NEAR(n.norm(), 1.0, 1e-12) << "triangle " << t;
    EXPECT_GT(n.dot((a + b + d) / 3.0), 0.0) << "triangle " << t;
    EXPECT_NEAR(n.dot(b - a), 0.0, 1e-12) << "triangle " << t;
    EXPECT_NEAR(n.dot(d - a), 0.0, 1e-12) << "triangle " << t;
    EXPECT_EQ(n, unit_triangle_normal(a, b, d)) << "triangle " << t;
  }
  EXPECT_THROW(ref.triangle_normal(ref.triangle_count()), std::out_of_range);
  EXPECT_EQ(unit_triangle_normal(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                 Eigen::Vector3d(2, 0, 0)),
            Eigen::Vector3d::Zero());
}

TEST(RemeshReference, TheSparseCurveIndexAnswersAsItsDenseArray) {
  std::vector<std::uint32_t> dense(1000, kNoCurve);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::uint32_t> at(0, 999), curve(0, 40);
  for (int i = 0; i < 60; ++i) dense[at(rng)] = curve(rng);
  dense.front() = 3;
  dense.back() = 7;
  const remesh_ops::SparseCurveIndex sparse(dense);
  for (std::size_t i = 0; i < dense.size(); ++i) EXPECT_EQ(sparse[i], dense[i]) << "index " << i;
  EXPECT_EQ(sparse[dense.size()], kNoCurve);
  EXPECT_EQ(sparse[1u << 31], kNoCurve);
  EXPECT_EQ(remesh_ops::SparseCurveIndex()[0], kNoCurve);
}

}  // namespace
}  // namespace acsmesh
