// TriangleBvh: exact closest points against brute force, degenerate triangles, TriMesh input.

#include "acsmesh/triangle_bvh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <thread>

#include <tbb/task_arena.h>

#include "mesh/median_split_tree.hpp"

#include "prep_test_support.hpp"
#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

struct TriangleSet {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

TriangleSet from_soup(const PolygonSoup& soup) {
  TriangleSet s{soup.points, {}};
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    auto c = soup.face(f);
    for (std::size_t i = 1; i + 1 < c.size(); ++i) s.triangles.push_back({c[0], c[i], c[i + 1]});
  }
  return s;
}

// Brute force over every triangle.
double brute_force_squared(const TriangleSet& s, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : s.triangles) {
    best =
        std::min(best, closest_point_on_triangle(p, s.points[t[0]], s.points[t[1]], s.points[t[2]])
                           .squared_distance);
  }
  return best;
}

// Random query points in the box grown by half its diagonal (inside and outside the surface).
std::vector<Eigen::Vector3d> random_queries(const TriangleSet& s, int n, std::uint64_t seed) {
  Eigen::AlignedBox3d box;
  for (const auto& p : s.points) box.extend(p);
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(0.5 * box.diagonal().norm());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> q;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d r(u(rng), u(rng), u(rng));
    q.push_back((box.min() - grow) + r.cwiseProduct(box.sizes() + 2 * grow));
  }
  return q;
}

void expect_matches_brute_force(const TriangleSet& s, int queries) {
  const TriangleBvh bvh(s.points, s.triangles);
  ASSERT_EQ(bvh.triangle_count(), s.triangles.size());
  for (const auto& p : random_queries(s, queries, 7)) {
    const SurfacePoint sp = bvh.closest_point(p);
    const double expected = brute_force_squared(s, p);
    EXPECT_NEAR(sp.squared_distance, expected, 1e-12 * (1 + expected));
    // The reported point lies on the reported triangle and is at the reported distance.
    const auto& t = bvh.triangle(sp.triangle);
    const SurfacePoint on =
        closest_point_on_triangle(sp.point, bvh.point(t[0]), bvh.point(t[1]), bvh.point(t[2]));
    EXPECT_LT(on.squared_distance, 1e-20 * (1 + expected));
    EXPECT_NEAR((sp.point - p).squaredNorm(), sp.squared_distance, 1e-12 * (1 + expected));
    EXPECT_NEAR(sp.barycentric.sum(), 1.0, 1e-12);
  }
}

TEST(TriangleBvh, MatchesBruteForceOnIcosphere) {
  expect_matches_brute_force(from_soup(testing::icosphere(2.0, 3, 0.2)), 500);
}

TEST(TriangleBvh, MatchesBruteForceOnFandisk) {
  expect_matches_brute_force(
      from_soup(testing::load_off_for_test(testing::data_path("fandisk.off"))), 300);
}

TEST(TriangleBvh, PointsOnTheSurfaceHaveZeroDistance) {
  const TriangleSet s = from_soup(testing::icosphere(1.0, 2));
  const TriangleBvh bvh(s.points, s.triangles);
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& tri = s.triangles[t];
    const Eigen::Vector3d c = (s.points[tri[0]] + s.points[tri[1]] + s.points[tri[2]]) / 3.0;
    const SurfacePoint sp = bvh.closest_point(c);
    EXPECT_LT(sp.squared_distance, 1e-24);
    EXPECT_EQ(sp.triangle, t);  // a centroid is interior to exactly one triangle
  }
}

TEST(TriangleBvh, RegionsOfOneTriangle) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  // Above the interior: the foot of the perpendicular.
  SurfacePoint s = closest_point_on_triangle({0.25, 0.25, 2}, a, b, c);
  EXPECT_NEAR((s.point - Eigen::Vector3d(0.25, 0.25, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(s.squared_distance, 4, 1e-14);
  // Beyond corner b.
  s = closest_point_on_triangle({2, -1, 0}, a, b, c);
  EXPECT_NEAR((s.point - b).norm(), 0, 1e-15);
  EXPECT_NEAR(s.barycentric[1], 1, 1e-15);
  // Beyond the hypotenuse: its midpoint.
  s = closest_point_on_triangle({1, 1, 0}, a, b, c);
  EXPECT_NEAR((s.point - Eigen::Vector3d(0.5, 0.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(s.squared_distance, 0.5, 1e-15);
}

TEST(TriangleBvh, DegenerateTrianglesGiveNoNaN) {
  // Zero area (one point repeated), collinear, and all three corners equal.
  TriangleSet s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 0}, {5, 5, 5}, {0, 3, 0}};
  s.triangles = {{0, 1, 2}, {0, 3, 1}, {4, 4, 4}, {5, 5, 0}};
  const TriangleBvh bvh(s.points, s.triangles);
  for (const auto& p : random_queries(s, 300, 3)) {
    const SurfacePoint sp = bvh.closest_point(p);
    ASSERT_TRUE(std::isfinite(sp.squared_distance));
    ASSERT_TRUE(sp.point.allFinite());
    ASSERT_TRUE(sp.barycentric.allFinite());
    EXPECT_NEAR(sp.squared_distance, brute_force_squared(s, p), 1e-12);
  }
  // The collinear triangle alone: distance to the segment [0, 2] on the x axis.
  const SurfacePoint sp =
      closest_point_on_triangle({1.5, 2, 0}, s.points[0], s.points[1], s.points[2]);
  EXPECT_NEAR(sp.squared_distance, 4, 1e-14);
  EXPECT_NEAR(sp.point.x(), 1.5, 1e-14);
}

TEST(TriangleBvh, FromTriMeshSkipsDeletedFaces) {
  const PolygonSoup soup = testing::icosphere(1.0, 1);
  TriMesh mesh;
  for (const auto& p : soup.points) mesh.add_vertex({p.x(), p.y(), p.z()});
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    auto c = soup.face(f);
    mesh.add_face(OpenMesh::VertexHandle(c[0]), OpenMesh::VertexHandle(c[1]),
                  OpenMesh::VertexHandle(c[2]));
  }
  const OpenMesh::FaceHandle removed(5);
  const auto fv = mesh.fv_range(removed);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (auto v : fv) centroid += to_eigen(mesh.point(v)) / 3.0;
  mesh.delete_face(removed, false);  // keep the vertices: indices stay valid

  const TriangleBvh bvh(mesh);
  EXPECT_EQ(bvh.triangle_count(), soup.num_faces() - 1);
  EXPECT_EQ(bvh.point_count(), soup.points.size());
  const SurfacePoint sp = bvh.closest_point(centroid);
  EXPECT_GT(sp.squared_distance, 1e-6);  // the hole is gone from the surface
  EXPECT_NE(bvh.source_face(sp.triangle), 5u);
  for (std::size_t t = 0; t < bvh.triangle_count(); ++t) {
    EXPECT_FALSE(mesh.status(OpenMesh::FaceHandle(bvh.source_face(t))).deleted());
  }
}

TEST(TriangleBvh, WithinRadiusAndConcurrentQueries) {
  const TriangleSet s = from_soup(testing::icosphere(1.0, 3));
  const TriangleBvh bvh(s.points, s.triangles);
  SurfacePoint out;
  EXPECT_FALSE(bvh.closest_point_within({3, 0, 0}, 1.0, out));  // distance 2 > 1
  ASSERT_TRUE(bvh.closest_point_within({3, 0, 0}, 4.5, out));
  EXPECT_NEAR(std::sqrt(out.squared_distance), 2.0, 1e-9);

  // Four threads querying the same BVH agree with a sequential run.
  const auto queries = random_queries(s, 400, 11);
  std::vector<double> sequential(queries.size()), parallel(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    sequential[i] = bvh.closest_point(queries[i]).squared_distance;
  }
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      for (std::size_t i = k; i < queries.size(); i += 4) {
        parallel[i] = bvh.closest_point(queries[i]).squared_distance;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(sequential, parallel);
}

TEST(TriangleBvh, RejectsIndicesOutOfRange) {
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(TriangleBvh(p, {{0, 1, 3}}), std::invalid_argument);
  EXPECT_NO_THROW(TriangleBvh(p, {{0, 1, 2}}));
}

TEST(TriangleBvh, ViewingAndMovedGiveTheSameBitsAsCopying) {
  const TriangleSet s = from_soup(testing::load_off_for_test(testing::data_path("fandisk.off")));
  const TriangleBvh copying(s.points, s.triangles);
  const TriangleBvh viewing = TriangleBvh::viewing(s.points, s.triangles);
  TriangleBvh moved_from(s.points, s.triangles);
  const TriangleBvh moved = std::move(moved_from);  // its views must follow the arrays
  EXPECT_EQ(viewing.node_count(), copying.node_count());
  for (const auto& p : random_queries(s, 300, 13)) {
    const SurfacePoint a = copying.closest_point(p);
    for (const TriangleBvh* other : {&viewing, &moved}) {
      const SurfacePoint b = other->closest_point(p);
      EXPECT_EQ(a.triangle, b.triangle);
      EXPECT_EQ(a.squared_distance, b.squared_distance);
      EXPECT_EQ(a.point, b.point);
      EXPECT_EQ(a.barycentric, b.barycentric);
    }
  }
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<std::array<std::uint32_t, 3>> bad = {{0, 1, 3}};
  EXPECT_THROW(TriangleBvh::viewing(p, bad), std::invalid_argument);
}

// The size formula against building the tree by recursion.
std::uint64_t nodes_by_recursion(std::uint64_t count, std::uint64_t leaf_size) {
  if (count <= leaf_size) return 1;
  return 1 + nodes_by_recursion(count / 2, leaf_size) +
         nodes_by_recursion(count - count / 2, leaf_size);
}

TEST(MedianSplitTree, NodeCountMatchesTheRecursion) {
  for (std::uint64_t leaf : {1, 2, 4, 7}) {
    for (std::uint64_t c = 1; c <= 3000; ++c) {
      ASSERT_EQ(median_split_tree_nodes(c, leaf), nodes_by_recursion(c, leaf)) << c << " " << leaf;
    }
    for (std::uint64_t c : {65535ull, 65536ull, 65537ull, 100003ull, (1ull << 20) + 5}) {
      ASSERT_EQ(median_split_tree_nodes(c, leaf), nodes_by_recursion(c, leaf)) << c << " " << leaf;
    }
  }
}

// Above the parallel threshold the two subtrees of a range are built concurrently: the nodes,
// and so every answer, are the same for one thread and for several, and still exact.
TEST(TriangleBvh, ParallelBuildGivesTheSameTreeForAnyThreadCount) {
  const TriangleSet s = from_soup(testing::icosphere(1.0, 6, 0.3));  // 81 920 triangles
  ASSERT_GT(s.triangles.size(), 80000u);
  std::optional<TriangleBvh> one, two;
  tbb::task_arena(1).execute([&] { one.emplace(s.points, s.triangles); });
  tbb::task_arena(2).execute([&] { two.emplace(s.points, s.triangles); });
  EXPECT_EQ(one->node_count(), median_split_tree_nodes(s.triangles.size(), TriangleBvh::kLeafSize));
  EXPECT_EQ(one->node_count(), two->node_count());
  const auto queries = random_queries(s, 60, 17);
  for (const auto& p : queries) {
    const SurfacePoint a = one->closest_point(p), b = two->closest_point(p);
    EXPECT_EQ(a.triangle, b.triangle);
    EXPECT_EQ(a.squared_distance, b.squared_distance);
    EXPECT_EQ(a.point, b.point);
    const double expected = brute_force_squared(s, p);
    EXPECT_NEAR(a.squared_distance, expected, 1e-12 * (1 + expected));
  }
}

// The brute-force answer with the BVH's tie rule: the lowest index of the nearest triangles.
std::uint32_t brute_force_triangle(const TriangleSet& s, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t index = 0;
  for (std::uint32_t i = 0; i < s.triangles.size(); ++i) {
    const auto& t = s.triangles[i];
    const double d2 = closest_point_on_triangle(p, s.points[t[0]], s.points[t[1]], s.points[t[2]])
                          .squared_distance;
    if (d2 < best) {
      best = d2;
      index = i;
    }
  }
  return index;
}

// Boxes are kept in float. Far from the origin a float step (0.125 at 1e6) is a hundred times
// the sphere's size, so boxes rounded to the nearest float instead of outwards would cut off
// triangles and give wrong answers.
TEST(TriangleBvh, FarFromTheOriginBoxesStillBoundTheirTriangles) {
  TriangleSet s = from_soup(testing::icosphere(1e-3, 3, 0.2));
  const Eigen::Vector3d offset(1e6 + 0.3, -2e6 - 0.7, 5e5 + 0.1);
  for (auto& p : s.points) p += offset;
  const TriangleBvh bvh(s.points, s.triangles);
  for (const auto& p : random_queries(s, 400, 11)) {
    const SurfacePoint sp = bvh.closest_point(p);
    EXPECT_EQ(sp.squared_distance, brute_force_squared(s, p));
    EXPECT_EQ(sp.triangle, brute_force_triangle(s, p));
  }
}

// A point above the centre of a fan is equally far from every fan triangle (their nearest
// point is the centre itself, exactly). Whatever the triangles' order, and so wherever the
// lowest-index one sits in the tree, that one is the answer.
TEST(TriangleBvh, TiesGoToTheLowestTriangleIndex) {
  constexpr int kRing = 48;
  TriangleSet s;
  s.points.push_back(Eigen::Vector3d::Zero());
  for (double radius : {1.0, 2.0}) {
    for (int i = 0; i < kRing; ++i) {
      const double a = 2 * M_PI * i / kRing;
      s.points.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.0);
    }
  }
  auto ring = [&](int r, int i) { return static_cast<std::uint32_t>(1 + r * kRing + i % kRing); };
  std::vector<std::array<std::uint32_t, 3>> fan, outer;
  for (int i = 0; i < kRing; ++i) {
    fan.push_back({0, ring(0, i), ring(0, i + 1)});
    outer.push_back({ring(0, i), ring(1, i), ring(1, i + 1)});
    outer.push_back({ring(0, i), ring(1, i + 1), ring(0, i + 1)});
  }
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    s.triangles = fan;
    s.triangles.insert(s.triangles.end(), outer.begin(), outer.end());
    std::shuffle(s.triangles.begin(), s.triangles.end(), rng);
    std::uint32_t lowest = ~0u;
    for (std::uint32_t i = 0; i < s.triangles.size(); ++i) {
      if (s.triangles[i][0] == 0) lowest = std::min(lowest, i);
    }
    const TriangleBvh bvh(s.points, s.triangles);
    for (double h : {0.0, 0.25, 3.0}) {
      const SurfacePoint sp = bvh.closest_point({0, 0, h});
      EXPECT_EQ(sp.squared_distance, h * h);
      EXPECT_EQ(sp.triangle, lowest) << "trial " << trial << ", height " << h;
    }
  }
}

TEST(TriangleBvh, EmptySet) {
  const TriangleBvh bvh;
  EXPECT_TRUE(bvh.empty());
  SurfacePoint out;
  EXPECT_FALSE(bvh.closest_point_within({0, 0, 0}, 1e300, out));
  EXPECT_FALSE(bvh.any_within({0, 0, 0}, 1e300));
}

// any_within answers what closest_point_within would, at radii around each point's own
// distance (just under, at and just over it, where a differing prune would show) and at
// random ones.
TEST(TriangleBvh, AnyWithinAnswersAsClosestPointWithin) {
  const TriangleSet s = from_soup(testing::icosphere(1.0, 3));
  const TriangleBvh bvh(s.points, s.triangles);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  int inside = 0, outside = 0;
  for (const auto& p : random_queries(s, 500, 19)) {
    const double d2 = bvh.closest_point(p).squared_distance;
    for (double r2 : {d2 * (1 - 1e-12), d2, d2 * (1 + 1e-12), u(rng) * d2}) {
      SurfacePoint out;
      const bool expected = bvh.closest_point_within(p, r2, out);
      ASSERT_EQ(bvh.any_within(p, r2), expected) << p.transpose() << " r2 " << r2;
      (expected ? inside : outside) += 1;
    }
  }
  EXPECT_GT(inside, 400);
  EXPECT_GT(outside, 800);
}

// Ignored triangles are as if they were not in the set: the answers equal those of a BVH over
// the others only (the same distances, and the same triangles in the full set's indices).
TEST(TriangleBvh, IgnoredTrianglesAreLeftOut) {
  const TriangleSet s = from_soup(testing::icosphere(1.0, 3));
  const TriangleBvh bvh(s.points, s.triangles);
  std::vector<std::uint8_t> ignored(s.triangles.size(), 0);
  TriangleSet kept{s.points, {}};
  std::vector<std::uint32_t> full_index;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    // The upper half of the sphere is ignored, and every third triangle of the lower.
    const auto& c = s.triangles[t];
    const double z = (s.points[c[0]] + s.points[c[1]] + s.points[c[2]]).z();
    ignored[t] = z > 0 || t % 3 == 0;
    if (!ignored[t]) {
      kept.triangles.push_back(c);
      full_index.push_back(static_cast<std::uint32_t>(t));
    }
  }
  const TriangleBvh others(kept.points, kept.triangles);
  int moved = 0;
  for (const auto& p : random_queries(s, 500, 23)) {
    SurfacePoint a, b;
    ASSERT_TRUE(bvh.closest_point_within(p, std::numeric_limits<double>::infinity(), a, ignored));
    ASSERT_TRUE(others.closest_point_within(p, std::numeric_limits<double>::infinity(), b));
    EXPECT_EQ(a.squared_distance, b.squared_distance);
    EXPECT_EQ(a.triangle, full_index[b.triangle]);
    EXPECT_FALSE(ignored[a.triangle]);
    moved += a.squared_distance > bvh.closest_point(p).squared_distance;
    for (double r2 : {a.squared_distance * (1 - 1e-12), a.squared_distance * (1 + 1e-12)}) {
      EXPECT_EQ(bvh.any_within(p, r2, ignored), others.any_within(p, r2));
    }
  }
  // Most queries above the equator had their nearest triangle left out.
  EXPECT_GT(moved, 150);
  // One flag per triangle, or the query throws instead of reading past the flags.
  const std::vector<std::uint8_t> short_flags(s.triangles.size() - 1, 0);
  SurfacePoint out;
  EXPECT_THROW(bvh.closest_point_within(Eigen::Vector3d::Zero(), 1.0, out, short_flags),
               std::invalid_argument);
  EXPECT_THROW(bvh.any_within(Eigen::Vector3d::Zero(), 1.0, short_flags), std::invalid_argument);
}

}  // namespace
}  // namespace acsmesh
