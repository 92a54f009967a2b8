// Remeshing across a crease sharper than 90° whose vertices' reference normals lean to one
// side. Triangles on the other side of the crease face away from those normals; the input
// triangles beside the crease must vouch for them, or that side is never remeshed there.

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "remesh_test_support.hpp"

namespace acsmesh {
namespace {

// A lens: two spherical caps meeting at a circular rim at 20° each (the normals turn 140°
// there, a closed crease without corners). The bottom cap's last ring of faces is a strip
// 0.2° wide along the rim, so the rim vertices' area-weighted normals are almost the top's.
PolygonSoup lens_with_a_narrow_strip() {
  const double rim = 0.5, half_angle = 20.0 * M_PI / 180.0;
  const double radius = rim / std::sin(half_angle);
  const int segments = 32;
  const std::vector<double> top_rings = {5, 10, 15, 20};
  const std::vector<double> bottom_rings = {5, 10, 15, 19.8, 20};
  PolygonSoup soup;
  auto cap_point = [&](double degrees, int k, double side) {
    const double polar = degrees * M_PI / 180.0, around = 2.0 * M_PI * k / segments;
    const double r = radius * std::sin(polar);
    const double z = side * (radius * std::cos(polar) - radius * std::cos(half_angle));
    return Eigen::Vector3d(r * std::cos(around), r * std::sin(around), z);
  };
  // Rings of one cap from its pole outwards; returns the index of each ring's first point.
  auto add_cap = [&](const std::vector<double>& rings, double side, std::uint32_t rim_start) {
    const auto pole = static_cast<std::uint32_t>(soup.points.size());
    soup.points.push_back(cap_point(0, 0, side));
    std::vector<std::uint32_t> start;
    for (std::size_t i = 0; i < rings.size(); ++i) {
      if (i + 1 == rings.size() && rim_start != kNoTriangle) {
        start.push_back(rim_start);  // the rim is shared with the other cap
        break;
      }
      start.push_back(static_cast<std::uint32_t>(soup.points.size()));
      for (int k = 0; k < segments; ++k) soup.points.push_back(cap_point(rings[i], k, side));
    }
    auto at = [&](std::size_t ring, int k) {
      return start[ring] + static_cast<std::uint32_t>(k % segments);
    };
    for (int k = 0; k < segments; ++k) {
      // Counter-clockwise seen from outside: the top cap from +z, the bottom one from −z.
      std::uint32_t f[3] = {pole, at(0, k), at(0, k + 1)};
      if (side < 0) std::swap(f[1], f[2]);
      soup.add_face(f);
    }
    for (std::size_t i = 0; i + 1 < start.size(); ++i) {
      for (int k = 0; k < segments; ++k) {
        std::uint32_t f[4] = {at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k + 1)};
        if (side < 0) std::swap(f[1], f[3]);
        soup.add_face(f);
      }
    }
    return start.back();
  };
  const std::uint32_t rim_start = add_cap(top_rings, 1.0, kNoTriangle);
  add_cap(bottom_rings, -1.0, rim_start);
  return soup;
}

// A closed lens remeshed on both sides of its rim: still a sphere, with the length and α aims.
void expect_both_sides_remeshed(const testing::RemeshPipeline& p, const TriMesh& m) {
  EXPECT_EQ(testing::boundary_loops(m), 0);
  EXPECT_EQ(testing::euler_characteristic(m), 2);
  EXPECT_GE(testing::share_in_range(m, *p.cs), 0.9);
  EXPECT_GE(testing::min_alpha(m, *p.cs, *p.reference), 0.2);
}

TEST(RemeshCrease, BothSidesOfASharpRimAreRemeshed) {
  auto p = testing::uniform_pipeline(lens_with_a_narrow_strip(), 0.04);
  const RemeshResult out = testing::run_remesh(p);
  expect_both_sides_remeshed(p, out.mesh);
}

// A surface of revolution about z from a profile of (r, z) points running from the top pole to
// the bottom pole over the outside (the poles have r = 0), `segments` points a ring.
PolygonSoup revolve(const std::vector<Eigen::Vector2d>& profile, int segments) {
  PolygonSoup soup;
  const auto rings = static_cast<std::uint32_t>(profile.size() - 2);
  soup.points.emplace_back(0.0, 0.0, profile.front().y());
  for (std::uint32_t i = 1; i <= rings; ++i) {
    for (int k = 0; k < segments; ++k) {
      const double around = 2.0 * M_PI * k / segments;
      soup.points.emplace_back(profile[i].x() * std::cos(around), profile[i].x() * std::sin(around),
                               profile[i].y());
    }
  }
  soup.points.emplace_back(0.0, 0.0, profile.back().y());
  const auto bottom = static_cast<std::uint32_t>(soup.points.size() - 1);
  auto at = [&](std::uint32_t ring, int k) { return 1 + ring * segments + k % segments; };
  for (int k = 0; k < segments; ++k) {
    const std::uint32_t top[3] = {0, at(0, k), at(0, k + 1)};
    const std::uint32_t low[3] = {bottom, at(rings - 1, k + 1), at(rings - 1, k)};
    soup.add_face(top);
    soup.add_face(low);
    for (std::uint32_t i = 0; i + 1 < rings; ++i) {
      const std::uint32_t q[4] = {at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k + 1)};
      soup.add_face(q);
    }
  }
  return soup;
}

// A lens whose rim is a crease between a top cap (normal 20° from the axis at the rim) and a
// bevel 0.001 wide (1/40 of the size asked for) that turns 80° from the top; below the bevel
// the bottom cap turns another 55° (not sharp), so the normals turn 135° across the rim and
// the bevel is part of the bottom side. The bisector of the top's and the bevel's normals is
// 95° from the bottom cap's, so triangles from the rim to the bottom cap faced away from it.
PolygonSoup lens_with_a_bevel() {
  const double rim = 0.5, width = 0.001, deg = M_PI / 180.0;
  const double top_half = 20.0 * deg, bottom_half = 25.0 * deg;
  const double top_radius = rim / std::sin(top_half);
  std::vector<Eigen::Vector2d> profile;
  for (double polar : {0.0, 5.0, 10.0, 15.0, 20.0}) {
    const double a = polar * deg;
    profile.emplace_back(top_radius * std::sin(a), top_radius * (std::cos(a) - std::cos(top_half)));
  }
  // The bevel's normal points 10° below the outward radial direction; it runs down from the rim.
  const Eigen::Vector2d bevel_normal(std::cos(-10.0 * deg), std::sin(-10.0 * deg));
  const Eigen::Vector2d q =
      Eigen::Vector2d(rim, 0.0) + width * Eigen::Vector2d(bevel_normal.y(), -bevel_normal.x());
  const double bottom_radius = q.x() / std::sin(bottom_half);
  for (double polar : {25.0, 20.0, 15.0, 10.0, 5.0, 0.0}) {
    const double a = polar * deg;
    profile.emplace_back(bottom_radius * std::sin(a),
                         q.y() - bottom_radius * (std::cos(a) - std::cos(bottom_half)));
  }
  return revolve(profile, 32);
}

TEST(RemeshCrease, ACreaseWithASliverBevelIsRemeshedOnBothSides) {
  auto p = testing::uniform_pipeline(lens_with_a_bevel(), 0.04);
  const RemeshResult out = testing::run_remesh(p);
  expect_both_sides_remeshed(p, out.mesh);
  EXPECT_LE(testing::max_distance_to_input(out.mesh, *p.reference), 2e-3);
}

}  // namespace
}  // namespace acsmesh
