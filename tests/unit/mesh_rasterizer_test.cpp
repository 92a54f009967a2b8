// The rasterizer behind `acsmesh render`: the model fills the middle of the picture, the
// border stays background, highlighted edges show in red, and bad sizes are refused.
#include "acsmesh/mesh_rasterizer.hpp"

#include <gtest/gtest.h>

#include "acsmesh/input_error.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

std::array<std::uint8_t, 3> pixel(const RasterImage& im, int x, int y) {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * im.width + x);
  return {im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
}

bool is_white(const std::array<std::uint8_t, 3>& p) {
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}
bool is_red(const std::array<std::uint8_t, 3>& p) {
  return p[0] > 150 && p[1] < 60 && p[2] < 60;
}

TEST(MeshRasterizer, SphereFillsTheCentreAndLeavesTheCornersWhite) {
  PreparedMesh sphere = prepare_mesh(testing::icosphere(1.0, 3));
  RasterImage im = rasterize_mesh(sphere.mesh, {}, {.width = 120, .height = 100});
  ASSERT_EQ(im.rgb.size(), 3u * 120 * 100);
  EXPECT_FALSE(is_white(pixel(im, 60, 50)));
  EXPECT_TRUE(is_white(pixel(im, 0, 0)));
  EXPECT_TRUE(is_white(pixel(im, 119, 99)));
  std::size_t red = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) red += is_red(pixel(im, x, y));
  EXPECT_EQ(red, 0u);  // nothing highlighted
}

TEST(MeshRasterizer, HighlightedEdgesAreRed) {
  PreparedMesh sphere = prepare_mesh(testing::icosphere(1.0, 2));
  std::vector<std::uint8_t> all(sphere.mesh.n_edges(), 1);
  RasterImage im = rasterize_mesh(sphere.mesh, all, {.width = 200, .height = 200});
  std::size_t red = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) red += is_red(pixel(im, x, y));
  EXPECT_GT(red, 500u);
}

TEST(MeshRasterizer, RejectsBadSizes) {
  PreparedMesh sphere = prepare_mesh(testing::icosphere(1.0, 1));
  EXPECT_THROW(rasterize_mesh(sphere.mesh, {}, {.width = 0}), InputError);
  EXPECT_THROW(rasterize_mesh(sphere.mesh, {}, {.width = 100, .height = 100000}), InputError);
}

}  // namespace
}  // namespace acsmesh
