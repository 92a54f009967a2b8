// Orientation and halfedge construction of prepare_mesh on broken and non-manifold inputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "acsmesh/mesh_summary.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "prep_test_support.hpp"

namespace acsmesh {
namespace {

using testing::data_path;
using testing::halfedge_problem;
using testing::load_obj_for_test;
using testing::load_off_for_test;

using Loop = std::vector<std::uint32_t>;

// Face as its cyclic vertex sequence started at the smallest input point (orientation kept).
Loop canonical(Loop ids) {
  std::rotate(ids.begin(), std::min_element(ids.begin(), ids.end()), ids.end());
  return ids;
}

// Every mesh face as input point indices (via vertex_origin).
std::vector<Loop> faces_as_origins(const PreparedMesh& p) {
  std::vector<Loop> out;
  for (auto f : p.mesh.faces()) {
    Loop ids;
    for (auto h : p.mesh.fh_range(f))
      ids.push_back(p.vertex_origin[p.mesh.from_vertex_handle(h).idx()]);
    out.push_back(canonical(ids));
  }
  return out;
}

TEST(PrepOrientation, RandomlyFlippedFacesReturnToOriginalOrientation) {
  const PolygonSoup original = load_off_for_test(data_path("fandisk.off"));
  PolygonSoup flipped = original;
  std::mt19937 rng(1234);
  std::bernoulli_distribution coin(0.3);
  std::size_t n_flipped = 0;
  for (std::size_t f = 0; f < flipped.num_faces(); ++f) {
    if (!coin(rng)) continue;
    std::reverse(flipped.corners.begin() + flipped.face_start[f],
                 flipped.corners.begin() + flipped.face_start[f + 1]);
    ++n_flipped;
  }
  ASSERT_GT(n_flipped, original.num_faces() / 4);
  const PreparedMesh p = prepare_mesh(flipped);
  EXPECT_EQ(p.report.faces_flipped, n_flipped);
  EXPECT_EQ(p.report.orientation_cuts, 0u);
  ASSERT_EQ(p.mesh.n_faces(), original.num_faces());
  const std::vector<Loop> got = faces_as_origins(p);
  for (std::size_t f = 0; f < original.num_faces(); ++f) {
    const auto in = original.face(f);
    ASSERT_EQ(got[f], canonical(Loop(in.begin(), in.end()))) << "face " << f;
  }
  EXPECT_TRUE(halfedge_problem(p.mesh).empty()) << halfedge_problem(p.mesh);
}

TEST(PrepOrientation, OpenMeshKeepsMajorityOrientation) {
  // Open suzanne, all faces reversed: no volume to go by, so the (reversed) majority stays.
  PolygonSoup s = load_obj_for_test(data_path("suzanne.obj"));
  for (std::size_t f = 0; f < s.num_faces(); ++f) {
    std::reverse(s.corners.begin() + s.face_start[f], s.corners.begin() + s.face_start[f + 1]);
  }
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.faces_flipped, 0u);
}

TEST(PrepOrientation, InsideOutClosedMeshIsTurnedOutward) {
  PolygonSoup s = testing::make_torus(12, 8);
  for (std::size_t f = 0; f < s.num_faces(); ++f) {
    std::reverse(s.corners.begin() + s.face_start[f], s.corners.begin() + s.face_start[f + 1]);
  }
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.faces_flipped, s.num_faces());
  EXPECT_GT(testing::signed_volume6(p.mesh), 0.0);
  PrepOptions keep;
  keep.orient_outward = false;
  const PreparedMesh q = prepare_mesh(s, keep);
  EXPECT_EQ(q.report.faces_flipped, 0u);
  EXPECT_LT(testing::signed_volume6(q.mesh), 0.0);
}

TEST(PrepOrientation, MoebiusStripGetsAnOrientationCut) {
  PolygonSoup s;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * std::numbers::pi * i / n;
    for (int side = -1; side <= 1; side += 2) {
      const double w = 0.3 * side, t = u / 2;
      s.points.emplace_back((1 + w * std::cos(t)) * std::cos(u),
                            (1 + w * std::cos(t)) * std::sin(u), w * std::sin(t));
    }
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a = 2 * i, b = 2 * i + 1;
    // The last quad joins back with the sides swapped: the half twist.
    const std::uint32_t c = i + 1 < n ? 2 * (i + 1) + 1 : 0, d = i + 1 < n ? 2 * (i + 1) : 1;
    const std::uint32_t q[4] = {a, b, c, d};
    s.add_face(q);
  }
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.orientation_cuts, 1u);
  EXPECT_EQ(p.mesh.n_faces(), std::size_t(n));
  EXPECT_EQ(p.report.non_manifold_vertices_split, 2u);  // both ends of the cut edge
  EXPECT_TRUE(halfedge_problem(p.mesh).empty()) << halfedge_problem(p.mesh);
  const MeshSummary m = summarize(p);
  EXPECT_EQ(m.components, 1u);
  EXPECT_EQ(m.boundary_loops, 1u);  // the strip's single boundary, now through the cut
}

TEST(PrepTopology, BeetleNonManifoldEdgesAreCutAndEveryFaceKept) {
  const PolygonSoup s = load_obj_for_test(data_path("beetle.obj"));
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.non_manifold_edges, 47u);
  // beetle has no degenerate or duplicate faces: every input face must be in the mesh.
  EXPECT_EQ(p.mesh.n_faces(), s.num_faces());
  EXPECT_TRUE(halfedge_problem(p.mesh).empty()) << halfedge_problem(p.mesh);
  // Every kept input face is a mesh face, up to orientation.
  std::multiset<Loop> mesh_sets;
  for (Loop f : faces_as_origins(p)) {
    std::sort(f.begin(), f.end());
    mesh_sets.insert(f);
  }
  std::size_t missing = 0;
  for (std::size_t f = 0; f < s.num_faces(); ++f) {
    Loop in(s.face(f).begin(), s.face(f).end());
    std::sort(in.begin(), in.end());
    missing += mesh_sets.count(in) == 0;
  }
  EXPECT_EQ(missing, 0u);
  // Non-manifold input edges: ≥ 3 mesh edge copies, each boundary and non-manifold.
  std::size_t nm_copies = 0;
  for (auto e : p.mesh.edges()) {
    const std::uint8_t fl = p.edge_flags[e.idx()];
    if (fl & kEdgeNonManifold) {
      ++nm_copies;
      EXPECT_TRUE(fl & kEdgeBoundary);
      EXPECT_TRUE(p.mesh.is_boundary(e));
    }
    EXPECT_EQ((fl & kEdgeBoundary) != 0, p.mesh.is_boundary(e));
  }
  EXPECT_GE(nm_copies, 3u * 47u);
  EXPECT_GT(p.report.non_manifold_vertices_split, 0u);
}

TEST(PrepTopology, SplitsBowtieVertexAndEdgeSharedByThreeFaces) {
  PolygonSoup s;
  // Two triangles touching at point 0 only, and a third fin on edge 1-2 of the first one.
  s.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {1, 0.5, 1}, {1, 0.5, -1}};
  const std::uint32_t t0[3] = {0, 1, 2}, t1[3] = {0, 3, 4}, t2[3] = {1, 5, 2}, t3[3] = {2, 6, 1};
  s.add_face(t0);
  s.add_face(t1);
  s.add_face(t2);
  s.add_face(t3);
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.non_manifold_edges, 1u);
  // Point 0: two fans; points 1 and 2: three fans each (one per face on the cut edge).
  EXPECT_EQ(p.report.non_manifold_vertices_split, 1u + 2u + 2u);
  EXPECT_EQ(p.mesh.n_vertices(), 7u + 5u);
  EXPECT_EQ(p.mesh.n_faces(), 4u);
  EXPECT_TRUE(halfedge_problem(p.mesh).empty()) << halfedge_problem(p.mesh);
  std::map<std::uint32_t, int> copies;
  for (auto v : p.mesh.vertices()) ++copies[p.vertex_origin[v.idx()]];
  EXPECT_EQ(copies[0], 2);
  EXPECT_EQ(copies[1], 3);
  EXPECT_EQ(copies[3], 1);
}

TEST(PrepTopology, TwoCubesSharingAnEdgeStayTwoClosedSurfaces) {
  PolygonSoup s = testing::make_cube();
  PolygonSoup other = testing::make_cube();
  // Second cube at (1,1,0): shares the edge x=1,y=1 (points 3 and 7) with the first.
  std::map<std::uint32_t, std::uint32_t> idx{{0, 3}, {4, 7}};
  for (std::uint32_t v = 0; v < 8; ++v) {
    if (idx.count(v)) continue;
    idx[v] = static_cast<std::uint32_t>(s.points.size());
    s.points.push_back(other.points[v] + Eigen::Vector3d(1, 1, 0));
  }
  for (std::size_t f = 0; f < other.num_faces(); ++f) {
    Loop q;
    for (std::uint32_t v : other.face(f)) q.push_back(idx[v]);
    s.add_face(q);
  }
  const PreparedMesh p = prepare_mesh(s);
  EXPECT_EQ(p.report.non_manifold_edges, 1u);
  EXPECT_TRUE(halfedge_problem(p.mesh).empty()) << halfedge_problem(p.mesh);
  const MeshSummary m = summarize(p);
  EXPECT_EQ(m.components, 2u);
  EXPECT_EQ(p.mesh.n_faces(), 12u);
}

TEST(PrepTopology, SuzanneHasThreeComponentsAndFourBoundaryLoops) {
  const MeshSummary m = summarize(prepare_mesh(load_obj_for_test(data_path("suzanne.obj"))));
  EXPECT_EQ(m.components, 3u);
  EXPECT_EQ(m.boundary_loops, 4u);
  EXPECT_TRUE(m.closed_component_genus.size() < m.components);
}

TEST(PrepTopology, CamelheadHasOneBoundaryLoopOf56Edges) {
  const PreparedMesh p = prepare_mesh(load_off_for_test(data_path("camelhead.off")));
  const MeshSummary m = summarize(p);
  EXPECT_EQ(m.boundary_loops, 1u);
  EXPECT_EQ(m.boundary_edges, 56u);
  EXPECT_EQ(m.components, 1u);
  EXPECT_TRUE(m.closed_component_genus.empty());
  EXPECT_TRUE(halfedge_problem(p.mesh).empty());
}

TEST(PrepTopology, GenusOfTorusIsOneAndOfCubeZero) {
  const MeshSummary t = summarize(prepare_mesh(testing::make_torus(16, 10)));
  ASSERT_EQ(t.closed_component_genus.size(), 1u);
  EXPECT_EQ(t.closed_component_genus[0], 1);
  EXPECT_EQ(t.boundary_loops, 0u);
  const MeshSummary c = summarize(prepare_mesh(testing::make_cube()));
  ASSERT_EQ(c.closed_component_genus.size(), 1u);
  EXPECT_EQ(c.closed_component_genus[0], 0);
}

}  // namespace
}  // namespace acsmesh
