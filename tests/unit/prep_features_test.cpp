// Sharp edges, chain filtering and corners of prepare_mesh.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <span>

#include "acsmesh/mesh_summary.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "prep_test_support.hpp"

namespace acsmesh {
namespace {

using testing::data_path;

std::size_t count_edges(const PreparedMesh& p, std::uint8_t flag) {
  std::size_t n = 0;
  for (std::uint8_t f : p.edge_flags) n += (f & flag) ? 1 : 0;
  return n;
}

std::size_t count_corners(const PreparedMesh& p) {
  std::size_t n = 0;
  for (auto v : p.mesh.vertices()) n += p.is_corner(v) ? 1 : 0;
  return n;
}

PrepOptions with_angle(double degrees) {
  PrepOptions o;
  o.sharp_angle_degrees = degrees;
  return o;
}

TEST(PrepFeatures, UnitCubeHas12SharpEdgesAnd8Corners) {
  const PreparedMesh p = prepare_mesh(testing::make_cube());
  EXPECT_EQ(count_edges(p, kEdgeSharp), 12u);
  EXPECT_EQ(count_edges(p, kEdgeBoundary), 0u);
  EXPECT_EQ(count_corners(p), 8u);
  for (auto v : p.mesh.vertices()) EXPECT_TRUE(p.vertex_flags[v.idx()] & kVertexBoundary);
  // Face normals are set and outward.
  for (auto f : p.mesh.faces()) {
    const auto c = p.mesh.calc_face_centroid(f) - OpenMesh::Vec3d(0.5, 0.5, 0.5);
    EXPECT_NEAR(OpenMesh::dot(p.mesh.normal(f), c), 0.5, 1e-12);
  }
}

TEST(PrepFeatures, SharpDetectionCanBeSwitchedOff) {
  PrepOptions o;
  o.detect_sharp_edges = false;
  const PreparedMesh p = prepare_mesh(testing::make_cube(), o);
  EXPECT_EQ(count_edges(p, kEdgeSharp), 0u);
  EXPECT_EQ(count_corners(p), 0u);
}

TEST(PrepFeatures, ChamferCubeDependsOnTheAngle) {
  // Faces meet at 45° (cube face to chamfer) and ~35° (chamfer to corner triangle).
  const PolygonSoup s = testing::load_off_for_test(data_path("chamfer-cube.off"));
  const PreparedMesh at60 = prepare_mesh(s, with_angle(60));
  EXPECT_EQ(count_edges(at60, kEdgeSharp), 0u);
  EXPECT_EQ(at60.report.sharp_candidates, 0u);
  const PreparedMesh at40 = prepare_mesh(s, with_angle(40));
  EXPECT_EQ(count_edges(at40, kEdgeSharp), 24u);
  EXPECT_EQ(at40.report.sharp_completed, 0u);  // closed loops: nothing dangles
}

TEST(PrepFeatures, CylinderRimsAreSharpWithoutCorners) {
  const PreparedMesh p = prepare_mesh(testing::load_obj_for_test(data_path("cylinder.obj")));
  EXPECT_EQ(count_edges(p, kEdgeSharp), 40u);
  EXPECT_EQ(count_corners(p), 0u);
  EXPECT_EQ(count_edges(p, kEdgeBoundary), 0u);
}

TEST(PrepFeatures, CornerAngleControlsTurningVertices) {
  // The 20-gon rim turns by 18° per vertex: corners once the corner angle is below that.
  PrepOptions o;
  o.corner_angle_degrees = 10;
  const PreparedMesh p = prepare_mesh(testing::load_obj_for_test(data_path("cylinder.obj")), o);
  EXPECT_EQ(count_corners(p), 40u);
}

TEST(PrepFeatures, FandiskHasFeatureChainsAndCorners) {
  const PreparedMesh p = prepare_mesh(testing::load_off_for_test(data_path("fandisk.off")));
  const std::size_t sharp = count_edges(p, kEdgeSharp);
  EXPECT_GT(sharp, 300u);
  EXPECT_GT(count_corners(p), 10u);
  EXPECT_EQ(sharp, p.report.sharp_candidates - p.report.sharp_parallel_dropped -
                       p.report.sharp_isolated_dropped + p.report.sharp_completed);
  // After filtering no sharp edge is isolated, and every corner is a feature vertex.
  std::vector<int> feature(p.mesh.n_vertices(), 0);
  for (auto e : p.mesh.edges()) {
    if (!p.is_feature_edge(e)) continue;
    ++feature[p.mesh.from_vertex_handle(p.mesh.halfedge_handle(e, 0)).idx()];
    ++feature[p.mesh.to_vertex_handle(p.mesh.halfedge_handle(e, 0)).idx()];
  }
  for (auto e : p.mesh.edges()) {
    if (!(p.edge_flags[e.idx()] & kEdgeSharp)) continue;
    const auto h = p.mesh.halfedge_handle(e, 0);
    EXPECT_GT(
        feature[p.mesh.from_vertex_handle(h).idx()] + feature[p.mesh.to_vertex_handle(h).idx()], 2);
  }
  for (auto v : p.mesh.vertices()) {
    if (p.is_corner(v)) {
      EXPECT_TRUE(p.vertex_flags[v.idx()] & kVertexBoundary);
    }
    EXPECT_EQ(feature[v.idx()] > 0, (p.vertex_flags[v.idx()] & kVertexBoundary) != 0);
    if (feature[v.idx()] > 0 && feature[v.idx()] != 2) {
      EXPECT_TRUE(p.is_corner(v));
    }
  }
}

// A flat 5×5 grid of triangles with the centre point raised by `height`.
PolygonSoup tent(double height) {
  PolygonSoup s;
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 5; ++i) s.points.emplace_back(i, j, (i == 2 && j == 2) ? height : 0.0);
  }
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const std::uint32_t a = j * 5 + i, b = a + 1, c = a + 6, d = a + 5;
      // Diagonals towards the centre so the raised point has 8 spokes.
      const bool flip = (i < 2) != (j < 2);
      const std::uint32_t t0[3] = {a, b, flip ? d : c}, t1[3] = {flip ? b : a, c, d};
      s.add_face(t0);
      s.add_face(t1);
    }
  }
  return s;
}

TEST(PrepFeatures, GridInteriorIsSmoothAndBoundaryLoopHasFourCorners) {
  const PreparedMesh p = prepare_mesh(tent(0.0));
  EXPECT_EQ(count_edges(p, kEdgeSharp), 0u);
  EXPECT_EQ(count_edges(p, kEdgeBoundary), 16u);
  EXPECT_EQ(count_corners(p), 4u);  // the square's corners turn by 90°, the rest by 0°
}

TEST(PrepFeatures, RaisedPointCreasesIntoAStarOfChains) {
  const PreparedMesh p = prepare_mesh(tent(3.0), with_angle(30));
  EXPECT_GT(p.report.sharp_candidates, 0u);
  // The centre is a junction of ≥ 3 sharp edges, hence a corner.
  const OpenMesh::VertexHandle centre(12);
  int sharp_at_centre = 0;
  for (auto h : p.mesh.voh_range(centre))
    sharp_at_centre += (p.edge_flags[p.mesh.edge_handle(h).idx()] & kEdgeSharp) ? 1 : 0;
  EXPECT_GE(sharp_at_centre, 3);
  EXPECT_TRUE(p.is_corner(centre));
}

// A flat strip whose middle line a-b carries a point m almost on it: the cap (a, b, m) has a
// noise normal (mostly along y) although the surface is flat.
TEST(PrepFeatures, NearDegenerateCapMakesNoSharpEdges) {
  PolygonSoup s;
  s.points = {{0, 0, 0}, {2, 0, 0}, {1, 1e-6, 1e-5}, {1, -1, 0}, {1, 1, 0}};  // a b m c e
  const std::uint32_t lower[3] = {0, 3, 1}, cap[3] = {0, 1, 2}, left[3] = {0, 2, 4},
                      right[3] = {2, 1, 4};
  for (const auto* f : {lower, cap, left, right}) s.add_face(std::span<const std::uint32_t>(f, 3));
  const PreparedMesh p = prepare_mesh(std::move(s));
  EXPECT_EQ(count_edges(p, kEdgeSharp), 0u);
  EXPECT_EQ(p.report.sharp_candidates, 0u);
}

// A flat fan whose triangle (o, p1, p2) is turned over (p1 and p2 swapped in angle), as a bad
// hole fill leaves it: its two spokes are folds, not creases.
TEST(PrepFeatures, FoldedFlapMakesNoSharpEdges) {
  PolygonSoup s;
  s.points.emplace_back(0, 0, 0);
  for (double degrees : {0.0, 70.0, 50.0, 120.0, 180.0, 240.0, 300.0}) {
    const double r = degrees * std::numbers::pi / 180.0;
    s.points.emplace_back(std::cos(r), std::sin(r), 0.0);
  }
  for (std::uint32_t i = 1; i <= 7; ++i) {
    const std::uint32_t f[3] = {0, i, i % 7 + 1};
    s.add_face(f);
  }
  const PreparedMesh p = prepare_mesh(std::move(s));
  EXPECT_EQ(count_edges(p, kEdgeSharp), 0u);
  EXPECT_EQ(p.report.sharp_candidates, 0u);
}

// A crease along x between sheet A (z = 0, y < 0) and sheet B, which folds up by 140°. With
// lens_width > 0 the crease's middle point is split into M1 (on A) and M2, lens_width away
// towards B, and the lens faces (P, M1, M2), (M1, R, M2) bevel the crease: 75° from A, 65° to B.
PolygonSoup crease_strip(double lens_width) {
  const double rad = std::numbers::pi / 180.0;
  const Eigen::Vector3d lens(0, std::cos(75 * rad), std::sin(75 * rad));
  const Eigen::Vector3d b_dir(0, std::cos(140 * rad), std::sin(140 * rad));
  PolygonSoup s;
  s.points = {{-1, 0, 0}, {0, 0, 0}, {1, 0, 0}, {-1, -1, 0}, {0, -1, 0}, {1, -1, 0}};  // P M1 R
  const Eigen::Vector3d m2 = lens_width * lens;
  s.points.emplace_back(m2.x(), m2.y(), m2.z());  // 6: M2 (M1 again when lens_width = 0)
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(-1, 0, 0), m2, Eigen::Vector3d(1, 0, 0)}) {
    const Eigen::Vector3d q = p + b_dir;
    s.points.emplace_back(q.x(), q.y(), q.z());  // 7 8 9: sheet B's far row
  }
  const std::uint32_t faces[][3] = {{3, 4, 1}, {3, 1, 0}, {4, 5, 2}, {4, 2, 1},  // sheet A
                                    {0, 6, 8}, {0, 8, 7}, {6, 2, 9}, {6, 9, 8},  // sheet B
                                    {0, 1, 6}, {1, 2, 6}};                       // lens
  for (const auto& f : faces) s.add_face(std::span<const std::uint32_t>(f, 3));
  return s;
}

// The lens's two candidate chains meet at 0.57° at P and R: only the stronger (A-side) stays.
TEST(PrepFeatures, CloseParallelCandidateOfABevelIsDropped) {
  const PreparedMesh p = prepare_mesh(crease_strip(0.01));
  EXPECT_EQ(p.report.sharp_candidates, 4u);
  EXPECT_EQ(p.report.sharp_parallel_dropped, 2u);
  ASSERT_EQ(count_edges(p, kEdgeSharp), 2u);
  for (auto e : p.mesh.edges()) {
    if (!(p.edge_flags[e.idx()] & kEdgeSharp)) continue;
    const auto h = p.mesh.halfedge_handle(e, 0);
    const auto a = p.mesh.point(p.mesh.from_vertex_handle(h)),
               b = p.mesh.point(p.mesh.to_vertex_handle(h));
    EXPECT_EQ(a[1], 0.0);  // on y = 0, z = 0: the A side P-M1-R
    EXPECT_EQ(b[1], 0.0);
    EXPECT_EQ(a[2], 0.0);
    EXPECT_EQ(b[2], 0.0);
  }
}

// Without the lens the same 140° crease is a plain sharp chain P-M-R and is kept.
TEST(PrepFeatures, RealCreaseIsKept) {
  PolygonSoup s = crease_strip(0.0);  // M2 = M1: welded, the lens faces vanish
  const PreparedMesh p = prepare_mesh(std::move(s));
  EXPECT_EQ(p.report.sharp_parallel_dropped, 0u);
  EXPECT_EQ(count_edges(p, kEdgeSharp), 2u);
}

// A thin face standing askew in a flat patch (its apex 0.02 above the long edge): 63° against
// each of its three neighbours, which agree with each other. Its three edges are noise, not a
// closed loop of sharp edges with three corners.
TEST(PrepFeatures, TiltedFaceInFlatSkinMakesNoSharpEdges) {
  PolygonSoup s;
  s.points = {{-1, 0, 0}, {1, 0, 0}, {0, 0.01, 0.02}, {0, -1, 0}, {0, 1, 0}};  // a b c d e
  const std::uint32_t tilted[3] = {0, 1, 2}, below[3] = {1, 0, 3}, right[3] = {2, 1, 4},
                      left[3] = {0, 2, 4};
  for (const auto* f : {tilted, below, right, left}) {
    s.add_face(std::span<const std::uint32_t>(f, 3));
  }
  const PreparedMesh p = prepare_mesh(std::move(s));
  EXPECT_EQ(p.report.sharp_candidates, 0u);
  EXPECT_EQ(count_edges(p, kEdgeSharp), 0u);
  EXPECT_EQ(count_corners(p), 4u);  // only the boundary square's four 90° turns
}

// A roof ridge along x over stations x = 0..10: each side slopes down by `slope` degrees, so
// the ridge turns the normal by twice that. Stations 5 and 6 slope by `middle` degrees.
PolygonSoup roof(double slope, double middle) {
  PolygonSoup s;
  const int n = 10;
  for (int i = 0; i <= n; ++i) {
    const double a = (i == 5 || i == 6 ? middle : slope) * std::numbers::pi / 180.0;
    s.points.emplace_back(i, -std::cos(a), -std::sin(a));  // 3i: left eave
    s.points.emplace_back(i, 0.0, 0.0);                    // 3i + 1: ridge
    s.points.emplace_back(i, std::cos(a), -std::sin(a));   // 3i + 2: right eave
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t l0 = 3 * i, r0 = l0 + 1, e0 = l0 + 2, l1 = l0 + 3, r1 = l0 + 4, e1 = l0 + 5;
    const std::uint32_t faces[4][3] = {{l0, r0, r1}, {l0, r1, l1}, {r0, e0, e1}, {r0, e1, r1}};
    for (const auto& f : faces) s.add_face(std::span<const std::uint32_t>(f, 3));
  }
  return s;
}

bool ridge_segment_is_sharp(const PreparedMesh& p, int station) {
  for (auto e : p.mesh.edges()) {
    const auto a = p.mesh.point(p.mesh.from_vertex_handle(p.mesh.halfedge_handle(e, 0)));
    const auto b = p.mesh.point(p.mesh.to_vertex_handle(p.mesh.halfedge_handle(e, 0)));
    const bool on_ridge = a[1] == 0 && a[2] == 0 && b[1] == 0 && b[2] == 0;
    if (on_ridge && std::min(a[0], b[0]) == station && std::max(a[0], b[0]) == station + 1) {
      return p.is_feature_edge(e) && !(p.edge_flags[e.idx()] & kEdgeBoundary);
    }
  }
  ADD_FAILURE() << "no ridge segment at station " << station;
  return false;
}

// A ridge turning 80° with a stretch turning only 50° (below the 60° sharp angle but above the
// 41° half-way cosine): the dangling chain ends are extended through it, one feature line.
// Turning 20° there, the stretch is no crease and the line stays cut.
TEST(PrepFeatures, ADanglingChainIsExtendedThroughAWeakerCreaseOnly) {
  const PreparedMesh weaker = prepare_mesh(roof(40.0, 25.0));
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(ridge_segment_is_sharp(weaker, i)) << i;
  EXPECT_LT(weaker.report.sharp_candidates, 10u);  // the middle came from the extension

  const PreparedMesh flat = prepare_mesh(roof(40.0, 10.0));
  EXPECT_FALSE(ridge_segment_is_sharp(flat, 5));
  EXPECT_TRUE(ridge_segment_is_sharp(flat, 0));
  EXPECT_TRUE(ridge_segment_is_sharp(flat, 9));
}

}  // namespace
}  // namespace acsmesh
