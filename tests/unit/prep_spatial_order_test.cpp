// Spatial order (spatial_order.cpp): preparation renumbers points and faces in Z-order when the
// file's face order has no locality, so the prepared mesh then depends on the surface, not on
// the order its file lists points and faces in, and neighbours lie close together in memory.
// A file order with locality is kept.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/remesh_pipeline.hpp"
#include "prep_test_support.hpp"

namespace acsmesh {
namespace {

void expect_same_mesh(const PreparedMesh& a, const PreparedMesh& b) {
  ASSERT_EQ(a.mesh.n_vertices(), b.mesh.n_vertices());
  ASSERT_EQ(a.mesh.n_faces(), b.mesh.n_faces());
  for (auto v : a.mesh.vertices()) {
    ASSERT_EQ(a.mesh.point(v), b.mesh.point(OpenMesh::VertexHandle(v.idx()))) << v.idx();
  }
  const PolygonSoup sa = to_soup(a.mesh), sb = to_soup(b.mesh);
  EXPECT_EQ(sa.corners, sb.corners);
  EXPECT_EQ(sa.face_start, sb.face_start);
  EXPECT_EQ(a.edge_flags, b.edge_flags);
  EXPECT_EQ(a.vertex_flags, b.vertex_flags);
}

TEST(PrepSpatialOrder, AFileOrderWithLocalityIsKept) {
  const PolygonSoup fandisk = testing::load_off_for_test(testing::data_path("fandisk.off"));
  const PreparedMesh p = prepare_mesh(fandisk);
  EXPECT_FALSE(p.report.spatially_reordered);
  const PolygonSoup back = to_soup(p.mesh);
  EXPECT_EQ(back.points, fandisk.points);  // fandisk needs no repair: the file, as it was
  EXPECT_EQ(back.corners, fandisk.corners);
}

TEST(PrepSpatialOrder, AnyOrderWithoutLocalityPreparesTheSameMesh) {
  const PolygonSoup fandisk = testing::load_off_for_test(testing::data_path("fandisk.off"));
  const PreparedMesh reference = prepare_mesh(testing::shuffled(fandisk, 1));
  EXPECT_TRUE(reference.report.spatially_reordered);
  expect_same_mesh(reference, prepare_mesh(testing::shuffled(fandisk, 2)));
  // A mesh of fewer than 1 024 faces keeps any order (fandisk in 764 quads).
  const PolygonSoup quads = testing::load_off_for_test(testing::data_path("fandisk_quads.off"));
  EXPECT_FALSE(prepare_mesh(testing::shuffled(quads, 3)).report.spatially_reordered);
  // The same surface: as many features as in the file's own order.
  const PreparedMesh in_file_order = prepare_mesh(fandisk);
  EXPECT_EQ(
      std::count(reference.edge_flags.begin(), reference.edge_flags.end(), kEdgeSharp),
      std::count(in_file_order.edge_flags.begin(), in_file_order.edge_flags.end(), kEdgeSharp));
}

// The whole pipeline then gives the same output for any such file (the sources scrambled for
// INT the same way), and one as good as for the file's own order.
TEST(PrepSpatialOrder, AnyOrderWithoutLocalityRemeshesTheSame) {
  const PolygonSoup fandisk = testing::load_off_for_test(testing::data_path("fandisk.off"));
  PipelineParameters p;
  p.hausdorff = 2e-3;
  p.quality.hausdorff_samples = 20000;
  const PipelineOutput a = run_remesh_pipeline(testing::shuffled(fandisk, 4), p);
  const PipelineOutput b = run_remesh_pipeline(testing::shuffled(fandisk, 7), p);
  const PipelineOutput file = run_remesh_pipeline(fandisk, p);
  const PolygonSoup sa = to_soup(a.outcome.result.mesh), sb = to_soup(b.outcome.result.mesh);
  EXPECT_GT(sa.num_faces(), 100u);
  EXPECT_EQ(sa.points, sb.points);
  EXPECT_EQ(sa.corners, sb.corners);
  const QualityReport& q = a.outcome.quality;
  EXPECT_LE(q.hausdorff, 2e-3);
  EXPECT_EQ(q.corners_kept, q.corners_input);
  EXPECT_EQ(q.inverted_triangles, 0u);
  const double size_ratio =
      static_cast<double>(sa.num_faces()) / static_cast<double>(file.outcome.result.mesh.n_faces());
  EXPECT_GT(size_ratio, 0.8);
  EXPECT_LT(size_ratio, 1.2);
}

// Consecutive faces are neighbours: the mean index distance across an edge is a small share of
// the mesh, where the shuffled file's is about a third of it.
TEST(PrepSpatialOrder, NeighboursAreCloseInMemory) {
  const PolygonSoup soup =
      testing::shuffled(testing::load_off_for_test(testing::data_path("fandisk.off")), 5);
  const PreparedMesh p = prepare_mesh(soup);
  const auto mean_gap = [](std::size_t n, auto&& pairs) {
    double sum = 0.0;
    std::size_t count = 0;
    pairs([&](std::size_t i, std::size_t j) {
      sum += static_cast<double>(i > j ? i - j : j - i);
      ++count;
    });
    return sum / static_cast<double>(count) / static_cast<double>(n);
  };
  const double faces = mean_gap(p.mesh.n_faces(), [&](auto&& add) {
    for (auto e : p.mesh.edges()) {
      if (p.mesh.is_boundary(e)) continue;
      add(p.mesh.face_handle(p.mesh.halfedge_handle(e, 0)).idx(),
          p.mesh.face_handle(p.mesh.halfedge_handle(e, 1)).idx());
    }
  });
  const double points = mean_gap(p.mesh.n_vertices(), [&](auto&& add) {
    for (auto e : p.mesh.edges()) {
      const auto h = p.mesh.halfedge_handle(e, 0);
      add(p.mesh.from_vertex_handle(h).idx(), p.mesh.to_vertex_handle(h).idx());
    }
  });
  const double shuffled_points = mean_gap(soup.points.size(), [&](auto&& add) {
    for (std::size_t f = 0; f < soup.num_faces(); ++f) {
      const auto face = soup.face(f);
      for (std::size_t k = 0; k < face.size(); ++k) add(face[k], face[(k + 1) % face.size()]);
    }
  });
  std::printf("mean index gap across an edge: faces %.4f, points %.4f (shuffled %.4f)\n", faces,
              points, shuffled_points);
  EXPECT_GT(shuffled_points, 0.25);
  EXPECT_LT(faces, 0.05);
  EXPECT_LT(points, 0.05);
}

}  // namespace
}  // namespace acsmesh
