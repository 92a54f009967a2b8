// A folded sliver of the input: one facet turned against all its neighbours (a scan's noise;
// bunny has some along its noisy creases). The input-facet test of the remesh operators refuses
// every triangle over it that follows the surface; the low-quality cleanup judges such a facet
// by the surface around it, as the quality report's inversion count does.

#include <gtest/gtest.h>

#include <cstdint>

#include "remesh/remesh_state.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

// A flat hexagonal patch in z = 0 around the edge a-b, whose lower side is split through v.
// v lies 0.01 above the line a-b, so the sliver (a, v, b) faces down while its neighbours
// (and the triangle above a-b it overlaps) face up.
PolygonSoup plate_with_a_folded_sliver() {
  PolygonSoup soup;
  soup.points = {{0, 0, 0},     {1, 0, 0},    {0.5, 0.01, 0}, {0.5, -0.6, 0},
                 {0.5, 0.6, 0}, {-0.6, 0, 0}, {1.6, 0, 0}};
  const std::uint32_t a = 0, b = 1, v = 2, x = 3, y = 4, l = 5, r = 6;
  for (const auto& t :
       {std::array{a, b, y}, std::array{a, v, b}, std::array{a, x, v}, std::array{v, x, b},
        std::array{l, a, y}, std::array{l, x, a}, std::array{b, r, y}, std::array{x, r, b}}) {
    soup.add_face(t);
  }
  return soup;
}

struct FoldedPlate {
  testing::RemeshPipeline p = testing::uniform_pipeline(plate_with_a_folded_sliver(), 0.2);
  std::uint32_t fold = kNoTriangle, flat = kNoTriangle;  // the folded facet, one facing up

  FoldedPlate() {
    for (std::uint32_t t = 0; t < p.reference->triangle_count(); ++t) {
      (p.reference->triangle_normal(t).z() < 0 ? fold : flat) = t;
    }
  }
};

TEST(RemeshFoldedFacet, TheSurfaceAroundAFoldedSliverFacesTheOtherWay) {
  const FoldedPlate plate;
  ASSERT_NE(plate.fold, kNoTriangle);
  const ReferenceGeometry& ref = *plate.p.reference;
  EXPECT_LT(ref.triangle_normal(plate.fold).z(), -0.99);
  EXPECT_GT(ref.surrounding_normal(plate.fold).z(), 1.0);  // its neighbours outweigh it
  EXPECT_GT(ref.surrounding_normal(plate.flat).z(), 1.0);
}

TEST(RemeshFoldedFacet, OnlyTheCleanupAcceptsATriangleOverAFoldThatFollowsTheSurface) {
  FoldedPlate plate;  // the state edits the start mesh in place
  ASSERT_NE(plate.fold, kNoTriangle);
  RemeshParameters params;
  remesh_ops::RemeshState s(plate.p.triangles.mesh, *plate.p.reference, *plate.p.cs, params);
  // A small triangle facing up over the fold; its first corner's input facet is the fold.
  const Eigen::Vector3d a(0.45, -0.02, 0.001), b(0.55, -0.02, 0.001), c(0.5, 0.05, 0.001);
  remesh_ops::VertexData over_fold, beside;
  over_fold.triangle = plate.fold;
  beside.triangle = plate.flat;
  double quality = 0;
  EXPECT_FALSE(s.triangle_ok(a, b, c, over_fold, beside, beside, quality));
  s.folded_facets_tolerated = true;
  EXPECT_TRUE(s.triangle_ok(a, b, c, over_fold, beside, beside, quality));
  EXPECT_GT(quality, 0.5);
  // Facing down over an upward facet whose surroundings face up too: still refused, even
  // with corner normals that agree with it (the input facet test alone decides).
  remesh_ops::VertexData down = beside;
  down.set_normal(-Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(s.triangle_ok(a, c, b, down, down, down, quality));
}

}  // namespace
}  // namespace acsmesh
