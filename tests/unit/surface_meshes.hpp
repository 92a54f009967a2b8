#pragma once
// Test-only generators of meshed analytic surfaces (spheres, cylinders, hemispheres), with
// known curvature for checking curvature estimation. Not part of the engine.

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::testing {

// Icosphere of radius r after `levels` 1:4 subdivisions; jitter > 0 moves every vertex
// tangentially by up to jitter × the local edge length (then back onto the sphere).
inline PolygonSoup icosphere(double r, int levels, double jitter = 0.0, std::uint64_t seed = 1) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& q : p) q.normalize();
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back((p[a] + p[b]).normalized());
      std::uint32_t id = static_cast<std::uint32_t>(p.size() - 1);
      mid[key] = id;
      return id;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (auto [a, b, c] : f) {
      std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  if (jitter > 0) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> d(-1, 1);
    const double edge = 1.1 / std::pow(2.0, levels);  // icosahedron edge ~1.05 on the unit sphere
    for (auto& q : p) {
      Eigen::Vector3d a = q.unitOrthogonal(), b = q.cross(a);
      q = (q + jitter * edge * (d(rng) * a + d(rng) * b)).normalized();
    }
  }
  PolygonSoup soup;
  for (auto& q : p) soup.points.push_back(r * q);
  for (auto& tri : f) soup.add_face(tri);
  return soup;
}

// Cube subdivided n×n per side and pushed onto the sphere of radius r: all quads.
inline PolygonSoup cube_sphere(double r, int n) {
  PolygonSoup soup;
  std::map<std::array<long, 3>, std::uint32_t> ids;
  auto vertex = [&](long i, long j, long k) {
    std::array<long, 3> key{i, j, k};
    auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    Eigen::Vector3d c(2.0 * i / n - 1, 2.0 * j / n - 1, 2.0 * k / n - 1);
    // Equal-angle mapping makes the quads more uniform than plain normalisation.
    Eigen::Vector3d q(std::tan(c.x() * M_PI / 4), std::tan(c.y() * M_PI / 4),
                      std::tan(c.z() * M_PI / 4));
    soup.points.push_back(r * q.normalized());
    std::uint32_t id = static_cast<std::uint32_t>(soup.points.size() - 1);
    ids[key] = id;
    return id;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      for (long a = 0; a < n; ++a) {
        for (long b = 0; b < n; ++b) {
          auto at = [&](long u, long v) {
            std::array<long, 3> c{};
            c[axis] = side ? n : 0;
            c[(axis + 1) % 3] = u;
            c[(axis + 2) % 3] = v;
            return vertex(c[0], c[1], c[2]);
          };
          std::array<std::uint32_t, 4> q = {at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)};
          if (!side) std::swap(q[1], q[3]);
          soup.add_face(q);
        }
      }
    }
  }
  return soup;
}

// Open tube of quads: radius r, height h, nu around, nv along the z axis.
inline PolygonSoup tube(double r, double h, int nu, int nv) {
  PolygonSoup soup;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < nu; ++i) {
      double a = 2 * M_PI * i / nu;
      soup.points.emplace_back(r * std::cos(a), r * std::sin(a), h * j / nv);
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * nu + (i % nu)); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      std::array<std::uint32_t, 4> q = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      soup.add_face(q);
    }
  return soup;
}

// Open upper hemisphere of radius r: latitude rings (quads) closed by a triangle fan at the
// pole; the boundary is the equator circle with nu vertices.
inline PolygonSoup hemisphere(double r, int nu, int rings) {
  PolygonSoup soup;
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < nu; ++i) {
      double u = 2 * M_PI * i / nu, v = M_PI / 2 * j / rings;
      soup.points.emplace_back(r * std::cos(v) * std::cos(u), r * std::cos(v) * std::sin(u),
                               r * std::sin(v));
    }
  soup.points.emplace_back(0, 0, r);
  const std::uint32_t pole = static_cast<std::uint32_t>(soup.points.size() - 1);
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * nu + (i % nu)); };
  for (int j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < nu; ++i) {
      std::array<std::uint32_t, 4> q = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      soup.add_face(q);
    }
  for (int i = 0; i < nu; ++i) {
    std::array<std::uint32_t, 3> t = {id(i, rings - 1), id(i + 1, rings - 1), pole};
    soup.add_face(t);
  }
  return soup;
}

}  // namespace acsmesh::testing
