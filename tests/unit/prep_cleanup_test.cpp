// Welding and face cleanup of prepare_mesh.

#include <gtest/gtest.h>

#include "acsmesh/input_error.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "prep_test_support.hpp"

namespace acsmesh {
namespace {

using testing::make_cube;

// Cube whose faces use their own copies of the corner points, displaced by `offset`.
PolygonSoup cube_with_separate_corners(double offset) {
  const PolygonSoup cube = make_cube();
  PolygonSoup s;
  for (std::size_t f = 0; f < cube.num_faces(); ++f) {
    std::vector<std::uint32_t> ids;
    for (std::uint32_t v : cube.face(f)) {
      ids.push_back(static_cast<std::uint32_t>(s.points.size()));
      s.points.push_back(cube.points[v] + Eigen::Vector3d::Constant(offset * double(f % 2)));
    }
    s.add_face(ids);
  }
  return s;
}

TEST(PrepCleanup, MergesPointsWithinTolerance) {
  // Copies 1e-6 apart (D = √3) merge at tolerance 1e-5·D.
  PrepOptions o;
  o.merge_tolerance = 1e-5;
  const PreparedMesh p = prepare_mesh(cube_with_separate_corners(1e-6), o);
  EXPECT_EQ(p.mesh.n_vertices(), 8u);
  EXPECT_EQ(p.report.vertices_merged, 24u - 8u);
  EXPECT_EQ(p.report.non_manifold_vertices_split, 0u);
  for (auto e : p.mesh.edges()) EXPECT_FALSE(p.mesh.is_boundary(e));
}

TEST(PrepCleanup, KeepsPointsBeyondTolerance) {
  PrepOptions o;
  o.merge_tolerance = 1e-9;
  const PreparedMesh p = prepare_mesh(cube_with_separate_corners(1e-6), o);
  // Faces 0, 2, 4 share 7 exact points; 1, 3, 5 share 7 others, shifted by 1e-6 ≫ 1e-9·D.
  EXPECT_EQ(p.report.vertices_merged, (12u - 7u) * 2);
  EXPECT_EQ(p.mesh.n_vertices(), 14u);
  EXPECT_TRUE(testing::halfedge_problem(p.mesh).empty());
}

TEST(PrepCleanup, ExactToleranceMergesOnlyIdenticalPoints) {
  PrepOptions o;
  o.merge_tolerance = 0.0;
  PolygonSoup s = cube_with_separate_corners(0.0);
  s.points[0].x() = -0.0;  // still the same point as +0
  const PreparedMesh p = prepare_mesh(s, o);
  EXPECT_EQ(p.mesh.n_vertices(), 8u);
  const PreparedMesh q = prepare_mesh(cube_with_separate_corners(1e-12), o);
  EXPECT_EQ(q.mesh.n_vertices(), 14u);
}

TEST(PrepCleanup, RemovesUnreferencedPoints) {
  PolygonSoup s = make_cube();
  s.points.emplace_back(5, 5, 5);
  s.points.insert(s.points.begin(), Eigen::Vector3d(-9, 0, 0));
  for (auto& c : s.corners) ++c;
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.unreferenced_vertices_removed, 2u);
  EXPECT_EQ(p.mesh.n_vertices(), 8u);
  // The far points do not count in D either.
  EXPECT_NEAR(p.diagonal, std::sqrt(3.0), 1e-12);
  for (auto v : p.mesh.vertices()) EXPECT_GE(p.vertex_origin[v.idx()], 1u);
}

TEST(PrepCleanup, RemovesDuplicateAndDegenerateFaces) {
  PolygonSoup s = make_cube();
  const std::uint32_t dup_reordered[4] = {3, 1, 0, 2};  // face 0's set, other order
  const std::uint32_t dup_reversed[4] = {1, 3, 2, 0};
  const std::uint32_t two_distinct[4] = {0, 1, 0, 1};
  const std::uint32_t repeats_to_two[3] = {4, 4, 5};
  const std::uint32_t collinear[3] = {0, 1, 8};
  s.points.emplace_back(2, 0, 0);  // point 8 on the line through 0 and 1
  s.add_face(dup_reordered);
  s.add_face(two_distinct);
  s.add_face(dup_reversed);
  s.add_face(repeats_to_two);
  s.add_face(collinear);
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.duplicate_faces_removed, 2u);
  EXPECT_EQ(p.report.degenerate_faces_removed, 3u);
  EXPECT_EQ(p.report.repeated_corners_dropped, 1u);       // 4 4 5 -> 4 5
  EXPECT_EQ(p.report.unreferenced_vertices_removed, 1u);  // point 8
  EXPECT_EQ(p.mesh.n_faces(), 6u);
  EXPECT_EQ(p.report.non_manifold_edges, 0u);
  EXPECT_TRUE(testing::halfedge_problem(p.mesh).empty());
}

TEST(PrepCleanup, WeldingCanMakeFacesDegenerate) {
  PolygonSoup s = make_cube();
  s.points.emplace_back(1e-12, 0, 0);  // merges into point 0
  const std::uint32_t sliver[3] = {0, 8, 1};
  s.add_face(sliver);
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.vertices_merged, 1u);
  EXPECT_EQ(p.report.degenerate_faces_removed, 1u);
  EXPECT_EQ(p.mesh.n_faces(), 6u);
}

TEST(PrepCleanup, ThrowsWhenNothingUsableRemains) {
  PolygonSoup empty;
  empty.points.emplace_back(0, 0, 0);
  try {
    prepare_mesh(empty);
    FAIL() << "no faces must throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::kDegenerate);
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos);
  }
  PolygonSoup flat;
  for (int i = 0; i < 3; ++i) flat.points.emplace_back(i, i, i);  // collinear
  const std::uint32_t f[3] = {0, 1, 2};
  flat.add_face(f);
  try {
    prepare_mesh(flat);
    FAIL() << "only degenerate faces must throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::kDegenerate);
  }
}

TEST(PrepCleanup, RejectsBadIndicesAndParameters) {
  PolygonSoup s = make_cube();
  s.corners[5] = 99;
  try {
    prepare_mesh(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::kIndexOutOfRange);
    EXPECT_NE(std::string(e.what()).find("face 1"), std::string::npos) << e.what();
  }
  PrepOptions o;
  o.merge_tolerance = -1;
  EXPECT_THROW(prepare_mesh(make_cube(), o), InputError);
  o = {};
  o.sharp_angle_degrees = std::nan("");
  EXPECT_THROW(prepare_mesh(make_cube(), o), InputError);
}

// Fuzzer finding (ply_reader_fuzzer, fuzz/regressions/): finite coordinates of about ±1e308
// overflow the bounding-box diagonal; welding then cast NaN cell coordinates to int64 (UB).
TEST(PrepCleanup, RejectsCoordinatesWhoseExtentOverflows) {
  PolygonSoup s = make_cube();
  s.points[0] = Eigen::Vector3d(-1.7e308, 0, 0);
  s.points[1] = Eigen::Vector3d(1.7e308, 0, 0);
  try {
    prepare_mesh(s);
    FAIL() << "an overflowing extent must throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::kNonFinite);
    EXPECT_NE(std::string(e.what()).find("diagonal overflows"), std::string::npos) << e.what();
  }
}

TEST(PrepCleanup, RejectsMeshScalesOutsideTheSupportedRange) {
  for (double scale : {1e-200, 1e-70, 1e70, 1e200}) {
    PolygonSoup s = make_cube();
    for (auto& p : s.points) p *= scale;
    try {
      prepare_mesh(s);
      FAIL() << "a cube scaled by " << scale << " must be refused";
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), InputError::Kind::kDegenerate);
      EXPECT_NE(std::string(e.what()).find("rescale the coordinates"), std::string::npos)
          << e.what();
    }
  }
  for (double scale : {1e-60, 1e60}) {  // inside the range: prepared like the unit cube
    PolygonSoup s = make_cube();
    for (auto& p : s.points) p *= scale;
    EXPECT_EQ(prepare_mesh(s).mesh.n_faces(), prepare_mesh(make_cube()).mesh.n_faces());
  }
}

TEST(PrepCleanup, ToSoupRoundTripsTheMesh) {
  const PreparedMesh p = prepare_mesh(make_cube());
  const PolygonSoup back = to_soup(p.mesh);
  const PolygonSoup cube = make_cube();
  ASSERT_EQ(back.num_faces(), 6u);
  EXPECT_EQ(back.corners, cube.corners);  // same vertex order, first corner kept
  EXPECT_EQ(back.points.size(), 8u);
}

}  // namespace
}  // namespace acsmesh
