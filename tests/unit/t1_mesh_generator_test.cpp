#include "acsmesh/t1_mesh_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "acsmesh/parametric_surface.hpp"

namespace acsmesh {
namespace {

TEST(T1MeshGenerator, HasPaperSizeAndMixedPolygons) {
  T1Stats stats;
  PolygonSoup soup = generate_t1_mesh({}, &stats);
  const double v = static_cast<double>(soup.num_points());
  EXPECT_NEAR(v, 23783, 0.02 * 23783);
  // The paper's T1 has 24 428 faces for 23 783 vertices.
  EXPECT_NEAR(static_cast<double>(soup.num_faces()), 24428, 0.1 * 24428);
  std::set<std::size_t> degrees;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) degrees.insert(soup.degree(f));
  for (std::size_t d = 3; d <= 8; ++d) EXPECT_TRUE(degrees.count(d)) << "no " << d << "-gon";
  EXPECT_LE(*degrees.rbegin(), 8u);
  EXPECT_GT(stats.degenerate_faces, 0u);
  EXPECT_GT(stats.duplicate_faces, 0u);
}

TEST(T1MeshGenerator, PointsLieOnTheSurface) {
  PolygonSoup soup = generate_t1_mesh({.seed = 2, .target_vertices = 3000});
  auto surface = make_t1_surface();
  for (std::size_t i = 0; i < soup.num_points(); i += 37) {
    SurfaceParameter q = surface->closest_parameter(soup.points[i]);
    EXPECT_LT((surface->point(q.u, q.v) - soup.points[i]).norm(), 1e-12);
  }
}

TEST(T1MeshGenerator, DeterministicPerSeed) {
  PolygonSoup a = generate_t1_mesh({.seed = 9, .target_vertices = 2000});
  PolygonSoup b = generate_t1_mesh({.seed = 9, .target_vertices = 2000});
  PolygonSoup c = generate_t1_mesh({.seed = 10, .target_vertices = 2000});
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.corners, b.corners);
  EXPECT_EQ(a.face_start, b.face_start);
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
  EXPECT_NE(a.corners, c.corners);
}

TEST(T1MeshGenerator, FacesAreSimpleLoops) {
  PolygonSoup soup = generate_t1_mesh({.seed = 4, .target_vertices = 2000});
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    auto face = soup.face(f);
    std::set<std::uint32_t> distinct(face.begin(), face.end());
    EXPECT_EQ(distinct.size(), face.size()) << "face " << f << " repeats a vertex";
  }
}

}  // namespace
}  // namespace acsmesh
