// The cube and cylinder generators of the paper's §7 examples: sizes near the paper's inputs,
// closed and outward, and with exactly the features remeshing must keep.
#include <gtest/gtest.h>

#include <cmath>

#include "acsmesh/cube_mesh_generator.hpp"
#include "acsmesh/cylinder_mesh_generator.hpp"
#include "acsmesh/input_error.hpp"
#include "acsmesh/prepared_mesh.hpp"

namespace acsmesh {
namespace {

std::size_t count_edges(const PreparedMesh& p, std::uint8_t flag) {
  std::size_t n = 0;
  for (std::uint8_t f : p.edge_flags) n += (f & flag) ? 1 : 0;
  return n;
}

std::size_t count_vertices(const PreparedMesh& p, std::uint8_t flag) {
  std::size_t n = 0;
  for (std::uint8_t f : p.vertex_flags) n += (f & flag) ? 1 : 0;
  return n;
}

// Signed volume by the divergence theorem over the polygon fans: positive when outward.
double signed_volume(const PolyMesh& mesh) {
  double v = 0.0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const auto p0 = mesh.point(*it);
    auto prev = mesh.point(*++it);
    for (++it; it.is_valid(); ++it) {
      const auto p = mesh.point(*it);
      v += OpenMesh::dot(p0, OpenMesh::cross(prev, p)) / 6.0;
      prev = p;
    }
  }
  return v;
}

TEST(CubeMeshGenerator, CoarseAndFineMatchThePaperInputs) {
  PolygonSoup coarse = generate_cube_mesh({.cells = 21});
  PolygonSoup fine = generate_cube_mesh({.cells = 54});
  // Paper Figs. 6-7: 2 592 and 17 571 points.
  EXPECT_NEAR(static_cast<double>(coarse.num_points()), 2592, 0.05 * 2592);
  EXPECT_NEAR(static_cast<double>(fine.num_points()), 17571, 0.05 * 17571);
  EXPECT_LT(coarse.num_faces(), 6u * 21 * 21);  // some quads merged into hexagons
}

TEST(CubeMeshGenerator, PreparesToAClosedCubeWithTwelveEdgesAndEightCorners) {
  const std::size_t n = 9;
  PreparedMesh p = prepare_mesh(generate_cube_mesh({.seed = 3, .cells = n}));
  EXPECT_EQ(count_edges(p, kEdgeBoundary), 0u);
  EXPECT_EQ(count_edges(p, kEdgeSharp), 12 * n);
  EXPECT_EQ(count_vertices(p, kVertexCorner), 8u);
  EXPECT_EQ(p.report.faces_flipped, 0u);
  EXPECT_NEAR(signed_volume(p.mesh), 1.0, 1e-9);
}

TEST(CubeMeshGenerator, DeterministicPerSeedAndRejectsBadOptions) {
  EXPECT_EQ(generate_cube_mesh({.seed = 5, .cells = 6}).points,
            generate_cube_mesh({.seed = 5, .cells = 6}).points);
  EXPECT_NE(generate_cube_mesh({.seed = 5, .cells = 6}).points,
            generate_cube_mesh({.seed = 6, .cells = 6}).points);
  EXPECT_THROW(generate_cube_mesh({.cells = 0}), InputError);
  EXPECT_THROW(generate_cube_mesh({.jitter = 0.7}), InputError);
  EXPECT_THROW(generate_cube_mesh({.side = std::nan("")}), InputError);
}

TEST(CylinderMeshGenerator, PreparesToAClosedCylinderWithTwoSharpCircles) {
  CylinderMeshOptions o{.around = 40, .along = 10, .rings = 4};
  PreparedMesh p = prepare_mesh(generate_cylinder_mesh(o));
  EXPECT_EQ(count_edges(p, kEdgeBoundary), 0u);
  EXPECT_EQ(count_edges(p, kEdgeSharp), 2 * o.around);
  EXPECT_EQ(p.report.faces_flipped, 0u);
  // Polygon volume of the inscribed prism: (m/2)·sin(2π/m)·r²·height.
  const double m = 40.0;
  const double expected = 0.5 * m * std::sin(2.0 * M_PI / m) * 0.25 * 2.0;
  EXPECT_NEAR(signed_volume(p.mesh), expected, 1e-9);
}

TEST(CylinderMeshGenerator, DefaultIsNearThePaperInputSize) {
  PolygonSoup soup = generate_cylinder_mesh();
  // Paper Fig. 8: 8 673 points, 7 222 faces.
  EXPECT_NEAR(static_cast<double>(soup.num_points()), 8673, 0.15 * 8673);
  EXPECT_THROW(generate_cylinder_mesh({.around = 2}), InputError);
}

}  // namespace
}  // namespace acsmesh
