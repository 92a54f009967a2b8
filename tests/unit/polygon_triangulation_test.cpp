// Polygon triangulation: ear clipping of hard single polygons, and whole prepared meshes whose
// triangulation must stay a manifold halfedge mesh with the polygon edges' flags.

#include "acsmesh/polygon_triangulation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/t1_mesh_generator.hpp"
#include "prep_test_support.hpp"

namespace acsmesh {
namespace {

using Loop = std::vector<Eigen::Vector3d>;
using Triangles = std::vector<std::array<std::uint32_t, 3>>;

Eigen::Vector3d newell_normal(const Loop& loop) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i) n += loop[i].cross(loop[(i + 1) % loop.size()]);
  return n.normalized();
}

// Checks the properties every triangulation of a simple polygon must have and returns the
// smallest triangle area along the polygon normal (relative to the polygon's area).
double check_triangulation(const Loop& loop, const Triangles& tris) {
  const std::size_t n = loop.size();
  EXPECT_EQ(tris.size(), n - 2);
  const Eigen::Vector3d normal = newell_normal(loop);
  double polygon_area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    polygon_area += 0.5 * loop[i].cross(loop[(i + 1) % n]).dot(normal);
  }
  // Every directed loop edge is used once, every diagonal once in each direction.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  double min_area = std::numeric_limits<double>::infinity(), total = 0;
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(t[k], n);
      ++directed[{t[k], t[(k + 1) % 3]}];
    }
    const double a = 0.5 * (loop[t[1]] - loop[t[0]]).cross(loop[t[2]] - loop[t[0]]).dot(normal);
    min_area = std::min(min_area, a);
    total += a;
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << edge.first << "-" << edge.second;
    const bool boundary = (edge.first + 1) % n == edge.second;
    if (!boundary) {
      EXPECT_EQ(directed.count({edge.second, edge.first}), 1u);
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_EQ(directed.count({i, static_cast<std::uint32_t>((i + 1) % n)}), 1u);
  }
  EXPECT_NEAR(total, polygon_area, 1e-9 * std::abs(polygon_area));
  return min_area / polygon_area;
}

Loop star(int points, double r_out, double r_in) {
  Loop l;
  for (int i = 0; i < 2 * points; ++i) {
    const double a = std::numbers::pi * i / points, r = (i % 2) ? r_in : r_out;
    l.emplace_back(r * std::cos(a), r * std::sin(a), 0);
  }
  return l;
}

// Applies a fixed rotation and offset so that nothing relies on the polygon lying in z = 0.
Loop moved(Loop l) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& p : l) p = r * p + Eigen::Vector3d(10, -3, 4);
  return l;
}

TEST(PolygonTriangulation, StarShaped) {
  const Loop l = moved(star(7, 1.0, 0.3));
  EXPECT_GT(check_triangulation(l, triangulate_polygon(l)), 1e-6);
}

TEST(PolygonTriangulation, LShaped) {
  const Loop l = moved({{0, 0, 0}, {3, 0, 0}, {3, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}});
  EXPECT_GT(check_triangulation(l, triangulate_polygon(l)), 1e-6);
}

TEST(PolygonTriangulation, CombShaped) {
  // A spine along the bottom with five gaps cut down to y = 0.5: most corners are reflex.
  Loop simple = {{0, 0, 0}, {10, 0, 0}, {10, 4, 0}};
  for (int k = 4; k >= 0; --k) {
    const double x = 2.0 * k;
    simple.emplace_back(x + 1.5, 4, 0);
    simple.emplace_back(x + 1.5, 0.5, 0);
    simple.emplace_back(x + 0.5, 0.5, 0);
    simple.emplace_back(x + 0.5, 4, 0);
    if (k == 0) simple.emplace_back(0, 4, 0);
  }
  const Loop m = moved(simple);
  EXPECT_GT(check_triangulation(m, triangulate_polygon(m)), 1e-6);
}

TEST(PolygonTriangulation, TwistedNonPlanar) {
  // A ring of 12 corners going up and down by ±0.4 of the radius, and a twisted strip.
  Loop ring;
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * std::numbers::pi * i / 12;
    ring.emplace_back(std::cos(a), std::sin(a), (i % 2 ? 0.4 : -0.4));
  }
  EXPECT_GT(check_triangulation(ring, triangulate_polygon(ring)), 1e-6);
  Loop strip;
  for (int i = 0; i <= 6; ++i) strip.emplace_back(i, 0, 0.15 * i);
  for (int i = 6; i >= 0; --i) strip.emplace_back(i, 1, -0.15 * i);
  EXPECT_GT(check_triangulation(strip, triangulate_polygon(strip)), 1e-6);
}

TEST(PolygonTriangulation, CollinearCornersMakeNoDegenerateTriangle) {
  // A rectangle with extra corners along its sides (as merged coplanar faces leave them).
  const Loop l = moved({{0, 0, 0},
                        {1, 0, 0},
                        {2, 0, 0},
                        {3, 0, 0},
                        {3, 1, 0},
                        {2, 1, 0},
                        {1, 1, 0},
                        {0, 1, 0},
                        {0, 0.5, 0}});
  const Triangles t = triangulate_polygon(l);
  EXPECT_GT(check_triangulation(l, t), 1e-3);
}

TEST(PolygonTriangulation, PicksTheBetterDiagonalOfAQuad) {
  // A thin rhombus: the short diagonal gives two fat triangles, the long one two slivers.
  const Loop l = {{-2, 0, 0}, {0, -0.5, 0}, {2, 0, 0}, {0, 0.5, 0}};
  const Triangles t = triangulate_polygon(l);
  check_triangulation(l, t);
  std::set<std::uint32_t> first(t[0].begin(), t[0].end()), second(t[1].begin(), t[1].end());
  // Both triangles hold corners 1 and 3 (the short diagonal).
  EXPECT_TRUE(first.count(1) && first.count(3)) << "long diagonal chosen";
  EXPECT_TRUE(second.count(1) && second.count(3));
}

TEST(PolygonTriangulation, RefusedDiagonalsAreAvoided) {
  // Square: refusing 0-2 leaves only the cut 1-3.
  const Loop l = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const auto refuse02 = [](std::uint32_t i, std::uint32_t j) {
    return !((i == 0 && j == 2) || (i == 2 && j == 0));
  };
  const Triangles t = triangulate_polygon(l, refuse02);
  check_triangulation(l, t);
  for (const auto& tri : t) {
    std::set<std::uint32_t> s(tri.begin(), tri.end());
    EXPECT_TRUE(s.count(1) && s.count(3));
  }
}

TEST(PolygonTriangulation, SmallAndSelfOverlappingInputs) {
  EXPECT_TRUE(triangulate_polygon(Loop{}).empty());
  EXPECT_TRUE(triangulate_polygon(Loop{{0, 0, 0}, {1, 0, 0}}).empty());
  EXPECT_EQ(triangulate_polygon(Loop{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).size(), 1u);
  // A bow tie (self-intersecting) and an all-collinear loop still give n - 2 triangles.
  const Loop bow = {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(triangulate_polygon(bow).size(), 2u);
  const Loop line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {1.5, 0, 0}};
  EXPECT_EQ(triangulate_polygon(line).size(), 3u);
}

// ---- whole meshes -------------------------------------------------------------------------

std::size_t count_flag(const std::vector<std::uint8_t>& flags, std::uint8_t bit) {
  std::size_t n = 0;
  for (auto f : flags) n += (f & bit) != 0;
  return n;
}

void check_mesh(const PreparedMesh& prepared, bool has_polygons = true,
                std::size_t max_inverted = 0) {
  const TriangulatedMesh t = triangulate_polygons(prepared);
  const PolyMesh& poly = prepared.mesh;
  EXPECT_TRUE(testing::halfedge_problem(t.mesh).empty()) << testing::halfedge_problem(t.mesh);
  ASSERT_EQ(t.mesh.n_vertices(), poly.n_vertices());
  for (std::size_t i = 0; i < poly.n_vertices(); ++i) {
    const OpenMesh::VertexHandle v(static_cast<int>(i));
    ASSERT_EQ(t.mesh.point(v), poly.point(v));
  }
  std::size_t expected_faces = 0, polygons = 0;
  for (auto f : poly.faces()) {
    expected_faces += poly.valence(f) - 2;
    polygons += poly.valence(f) > 3;
  }
  EXPECT_EQ(polygons > 0, has_polygons);
  EXPECT_EQ(t.mesh.n_faces(), expected_faces);
  ASSERT_EQ(t.face_polygon.size(), t.mesh.n_faces());
  ASSERT_EQ(t.edge_flags.size(), t.mesh.n_edges());
  EXPECT_EQ(t.vertex_flags, prepared.vertex_flags);
  EXPECT_EQ(count_flag(t.edge_flags, kEdgeSharp), count_flag(prepared.edge_flags, kEdgeSharp));
  EXPECT_EQ(count_flag(t.edge_flags, kEdgeBoundary),
            count_flag(prepared.edge_flags, kEdgeBoundary));
  // Boundary edges of the halfedge mesh are those of the polygon mesh: no new holes or seams.
  std::size_t tri_boundary = 0, poly_boundary = 0;
  for (auto e : t.mesh.edges()) tri_boundary += t.mesh.is_boundary(e);
  for (auto e : poly.edges()) poly_boundary += poly.is_boundary(e);
  EXPECT_EQ(tri_boundary, poly_boundary);
  // Diagonals carry no flag; polygon edges keep theirs.
  for (auto e : t.mesh.edges()) {
    const auto h = t.mesh.halfedge_handle(e, 0);
    const auto ph = poly.find_halfedge(t.mesh.from_vertex_handle(h), t.mesh.to_vertex_handle(h));
    const std::uint8_t expected =
        ph.is_valid() ? prepared.edge_flags[poly.edge_handle(ph).idx()] : 0;
    ASSERT_EQ(t.edge_flags[e.idx()], expected);
  }
  // No triangle points against its polygon's normal, unless the polygon is a quad that
  // overlaps itself in its best-fit plane (then both diagonals leave an inverted triangle, and
  // the fallback must keep the inversion small).
  std::size_t inverted = 0;
  for (auto f : t.mesh.faces()) {
    std::vector<Eigen::Vector3d> p;
    for (auto v : t.mesh.fv_range(f)) p.push_back(to_eigen(t.mesh.point(v)));
    const OpenMesh::FaceHandle pf(static_cast<int>(t.face_polygon[f.idx()]));
    const Eigen::Vector3d n = to_eigen(poly.normal(pf));
    if ((p[1] - p[0]).cross(p[2] - p[0]).dot(n) > 0) continue;
    std::vector<Eigen::Vector3d> q;
    for (auto v : poly.fv_range(pf)) q.push_back(to_eigen(poly.point(v)));
    ASSERT_EQ(q.size(), 4u) << "inverted triangle in polygon " << pf.idx();
    const auto area = [&](int a, int b, int c) { return (q[b] - q[a]).cross(q[c] - q[a]).dot(n); };
    EXPECT_FALSE(area(0, 1, 2) > 0 && area(0, 2, 3) > 0) << "polygon " << pf.idx();
    EXPECT_FALSE(area(0, 1, 3) > 0 && area(1, 2, 3) > 0) << "polygon " << pf.idx();
    ++inverted;
  }
  EXPECT_LE(inverted, max_inverted);
}

PreparedMesh prepared_file(const std::string& name) {
  return prepare_mesh(read_mesh_file(testing::data_path(name)));
}

TEST(PolygonTriangulationMesh, FandiskQuads) {
  check_mesh(prepared_file("fandisk_quads.off"));
}
TEST(PolygonTriangulationMesh, SpotControlMesh) {
  // Two mirrored quads by the ears fold over themselves: one triangle of each must invert.
  check_mesh(prepared_file("spot_control_mesh.obj"), true, 2);
}
TEST(PolygonTriangulationMesh, Beetle) {
  // All triangles, with cut edges: they must pass through with their flags.
  check_mesh(prepared_file("beetle.obj"), false);
}
TEST(PolygonTriangulationMesh, Cylinder) {
  check_mesh(prepared_file("cylinder.obj"));
}

TEST(PolygonTriangulationMesh, T1MixedPolygons) {
  T1Options o;
  o.target_vertices = 3000;
  const PreparedMesh p = prepare_mesh(generate_t1_mesh(o));
  std::size_t max_valence = 0;
  for (auto f : p.mesh.faces()) max_valence = std::max<std::size_t>(max_valence, p.mesh.valence(f));
  EXPECT_GE(max_valence, 6u);
  check_mesh(p);
}

TEST(PolygonTriangulationMesh, Deterministic) {
  const PreparedMesh p = prepared_file("spot_control_mesh.obj");
  const TriangulatedMesh a = triangulate_polygons(p), b = triangulate_polygons(p);
  ASSERT_EQ(a.mesh.n_faces(), b.mesh.n_faces());
  for (auto f : a.mesh.faces()) {
    std::vector<int> fa, fb;
    for (auto v : a.mesh.fv_range(f)) fa.push_back(v.idx());
    for (auto v : b.mesh.fv_range(f)) fb.push_back(v.idx());
    ASSERT_EQ(fa, fb);
  }
}

}  // namespace
}  // namespace acsmesh
