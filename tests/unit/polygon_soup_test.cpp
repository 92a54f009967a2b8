#include "acsmesh/polygon_soup.hpp"

#include <gtest/gtest.h>

#include <array>

namespace acsmesh {
namespace {

TEST(PolygonSoup, KeepsMixedFaceDegrees) {
  PolygonSoup soup;
  for (int i = 0; i < 5; ++i) soup.points.emplace_back(i, 0, 0);
  std::array<std::uint32_t, 3> tri{0, 1, 2};
  std::array<std::uint32_t, 4> quad{0, 2, 3, 4};
  soup.add_face(tri);
  soup.add_face(quad);
  EXPECT_EQ(soup.num_faces(), 2u);
  EXPECT_EQ(soup.degree(0), 3u);
  EXPECT_EQ(soup.degree(1), 4u);
  EXPECT_EQ(soup.face(1)[3], 4u);
  EXPECT_FALSE(soup.all_triangles());
}

}  // namespace
}  // namespace acsmesh
