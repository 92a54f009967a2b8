#include "acsmesh/parametric_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

namespace acsmesh {
namespace {

TEST(ParametricSurface, SphereCurvaturesAreOneOverRadius) {
  auto sphere = make_sphere(2.5);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 6.28), v(-1.4, 1.4);
  for (int k = 0; k < 100; ++k) {
    PrincipalCurvatures c = sphere->curvatures(u(rng), v(rng));
    EXPECT_NEAR(std::abs(c.k1), 0.4, 1e-12);
    EXPECT_NEAR(std::abs(c.k2), 0.4, 1e-12);
    EXPECT_NEAR(c.d1.dot(c.normal), 0.0, 1e-12);
    EXPECT_NEAR(c.d1.cross(c.d2).dot(c.normal), 1.0, 1e-12);  // right-handed frame
  }
}

TEST(ParametricSurface, CylinderHasZeroCurvatureAlongAxis) {
  auto cyl = make_cylinder(0.5, -1, 1);
  PrincipalCurvatures c = cyl->curvatures(1.0, 0.3);
  EXPECT_NEAR(std::abs(c.k1), 2.0, 1e-12);
  EXPECT_NEAR(c.k2, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(c.d2.z()), 1.0, 1e-12);
}

TEST(ParametricSurface, CircularTorusMatchesClosedForm) {
  const double R = 0.05, r = 0.02;
  auto torus = make_elliptic_torus(R, r, R, r, r);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(0, 6.283185307179586);
  for (int k = 0; k < 200; ++k) {
    double u = angle(rng), v = angle(rng);
    PrincipalCurvatures c = torus->curvatures(u, v);
    double meridian = 1.0 / r;
    double parallel = std::cos(v) / (R + r * std::cos(v));
    // k1 is the larger in magnitude: always the meridian here since |parallel| < 1/r.
    EXPECT_NEAR(std::abs(c.k1), meridian, 1e-9 * meridian);
    EXPECT_NEAR(std::abs(c.k2), std::abs(parallel), 1e-9 * meridian);
  }
}

TEST(ParametricSurface, ClosestParameterRecoversOffsetPoints) {
  auto t1 = make_t1_surface();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0, 6.283185307179586), offset(-0.003, 0.003);
  for (int k = 0; k < 200; ++k) {
    double u = angle(rng), v = angle(rng);
    Eigen::Vector3d on = t1->point(u, v);
    Eigen::Vector3d n = t1->curvatures(u, v).normal;
    double t = offset(rng);  // well inside the smallest curvature radius (0.01 of T1)
    Eigen::Vector3d p = on + t * n;
    SurfaceParameter q = t1->closest_parameter(p);
    EXPECT_LT((t1->point(q.u, q.v) - on).norm(), 1e-9) << "u=" << u << " v=" << v << " t=" << t;
  }
}

}  // namespace
}  // namespace acsmesh
