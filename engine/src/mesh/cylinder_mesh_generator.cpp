#include "acsmesh/cylinder_mesh_generator.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "mesh/seeded_random.hpp"

namespace acsmesh {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

void check_options(const CylinderMeshOptions& o) {
  auto bad = [](const char* field, const std::string& why) {
    throw InputError(InputError::Kind::kInvalidParameter, "cylinder generator", field, why);
  };
  if (o.around < 3 || o.around > 100000) bad("around", "must be in [3, 100000]");
  if (o.along < 1 || o.along > 100000) bad("along", "must be in [1, 100000]");
  if (o.rings < 1 || o.rings > 10000) bad("rings", "must be in [1, 10000]");
  if (o.around * (o.along + 1 + 2 * o.rings) > 50'000'000) bad("around", "mesh too large");
  if (!(std::isfinite(o.radius) && o.radius > 0.0)) bad("radius", "must be finite and > 0");
  if (!(std::isfinite(o.height) && o.height > 0.0)) bad("height", "must be finite and > 0");
  if (!(o.merge_share >= 0.0 && o.merge_share <= 1.0)) bad("merge_share", "must be in [0, 1]");
}

}  // namespace

PolygonSoup generate_cylinder_mesh(const CylinderMeshOptions& o) {
  check_options(o);
  PolygonSoup soup;
  const std::size_t m = o.around;
  auto circle_point = [&](double r, std::size_t k, double z) {
    const double t = kTwoPi * static_cast<double>(k) / static_cast<double>(m);
    return Eigen::Vector3d(r * std::cos(t), r * std::sin(t), z);
  };
  // Side rings 0..along, bottom to top; row i holds points i*m .. i*m+m-1.
  for (std::size_t i = 0; i <= o.along; ++i) {
    const double z = -0.5 * o.height + o.height * static_cast<double>(i) / o.along;
    for (std::size_t k = 0; k < m; ++k) soup.points.push_back(circle_point(o.radius, k, z));
  }
  auto side = [&](std::size_t i, std::size_t k) {
    return static_cast<std::uint32_t>(i * m + k % m);
  };
  SeededRandom random(o.seed);
  for (std::size_t i = 0; i < o.along; ++i) {
    for (std::size_t k = 0; k < m;) {
      // Outward normal: the loop runs counter-clockwise seen from outside (+k, then +z).
      if (k + 2 <= m && random.uniform() < o.merge_share) {
        soup.add_face(std::vector<std::uint32_t>{side(i, k), side(i, k + 1), side(i, k + 2),
                                                 side(i + 1, k + 2), side(i + 1, k + 1),
                                                 side(i + 1, k)});
        k += 2;
      } else {
        soup.add_face(std::vector<std::uint32_t>{side(i, k), side(i, k + 1), side(i + 1, k + 1),
                                                 side(i + 1, k)});
        k += 1;
      }
    }
  }
  // Caps: rings from the rim inwards (ring 0 is the side's end row), then a centre point.
  for (int top = 0; top < 2; ++top) {
    const double z = top ? 0.5 * o.height : -0.5 * o.height;
    std::vector<std::uint32_t> ring_start{static_cast<std::uint32_t>(top ? o.along * m : 0)};
    for (std::size_t r = 1; r < o.rings; ++r) {
      ring_start.push_back(static_cast<std::uint32_t>(soup.points.size()));
      const double radius = o.radius * static_cast<double>(o.rings - r) / o.rings;
      for (std::size_t k = 0; k < m; ++k) soup.points.push_back(circle_point(radius, k, z));
    }
    const auto centre = static_cast<std::uint32_t>(soup.points.size());
    soup.points.emplace_back(0.0, 0.0, z);
    auto ring = [&](std::size_t r, std::size_t k) {
      return static_cast<std::uint32_t>(ring_start[r] + k % m);
    };
    // Seen from outside, the top cap runs counter-clockwise in (x, y); the bottom one reverses.
    auto emit = [&](std::vector<std::uint32_t> loop) {
      if (!top) std::reverse(loop.begin() + 1, loop.end());
      soup.add_face(loop);
    };
    for (std::size_t r = 0; r + 1 < o.rings; ++r) {
      for (std::size_t k = 0; k < m; ++k) {
        emit({ring(r, k), ring(r, k + 1), ring(r + 1, k + 1), ring(r + 1, k)});
      }
    }
    for (std::size_t k = 0; k < m; ++k)
      emit({ring(o.rings - 1, k), ring(o.rings - 1, k + 1), centre});
  }
  return soup;
}

}  // namespace acsmesh
