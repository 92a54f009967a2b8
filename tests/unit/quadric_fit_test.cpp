#include "acsmesh/quadric_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "acsmesh/parametric_surface.hpp"

namespace acsmesh {
namespace {

// Points of a surface patch around (u0, v0), as a mesh's layers would give them.
std::vector<Eigen::Vector3d> patch(const ParametricSurface& s, double u0, double v0, double h,
                                   int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> d(-h, h);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) pts.push_back(s.point(u0 + d(rng), v0 + d(rng)));
  return pts;
}

TEST(QuadricFit, RecoversSphereCurvatureAtAnyScale) {
  for (double r : {1e-3, 1.0, 1e4}) {
    auto sphere = make_sphere(r);
    std::mt19937_64 rng(11);
    auto pts = patch(*sphere, 0.7, 0.3, 0.05, 30, rng);
    Eigen::Vector3d centre = sphere->point(0.7, 0.3);
    auto fit = QuadricFit::fit(pts, centre, centre.normalized(), INFINITY);
    ASSERT_TRUE(fit.ok()) << to_string(fit.rejection());
    PrincipalCurvatures c = fit.curvatures_at(centre);
    EXPECT_NEAR(std::abs(c.k1) * r, 1.0, 0.01);
    EXPECT_NEAR(std::abs(c.k2) * r, 1.0, 0.01);
    EXPECT_GT(c.normal.dot(centre.normalized()), 0.999);
  }
}

TEST(QuadricFit, CylinderAxisIsTheFlatDirection) {
  auto cyl = make_cylinder(2.0, -10, 10);
  std::mt19937_64 rng(12);
  auto pts = patch(*cyl, 1.0, 0.0, 0.1, 25, rng);
  Eigen::Vector3d centre = cyl->point(1.0, 0.0);
  auto fit = QuadricFit::fit(pts, centre, Eigen::Vector3d(centre.x(), centre.y(), 0), INFINITY);
  ASSERT_TRUE(fit.ok());
  PrincipalCurvatures c = fit.curvatures_at(centre);
  EXPECT_NEAR(std::abs(c.k1), 0.5, 0.005);
  EXPECT_NEAR(c.k2, 0.0, 0.005);
  EXPECT_GT(std::abs(c.d2.z()), std::cos(5.0 * M_PI / 180.0));
}

// Projections onto patches take the normal alone; it must be the one curvatures_at gives, to
// the bit, at points on and off the quadric.
TEST(QuadricFit, NormalAtIsTheCurvaturesNormal) {
  auto sphere = make_sphere(3.0);
  std::mt19937_64 rng(13);
  auto pts = patch(*sphere, 0.4, 1.1, 0.2, 40, rng);
  const Eigen::Vector3d centre = sphere->point(0.4, 1.1);
  const auto fit = QuadricFit::fit(pts, centre, centre.normalized(), INFINITY);
  ASSERT_TRUE(fit.ok());
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p = centre + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    const Eigen::Vector3d n = fit.normal_at(p);
    EXPECT_EQ(n, fit.curvatures_at(p).normal) << p.transpose();
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  }
}

// The reference keeps its patches as float graphs: projections move by rounding of the patch's
// own size only, also where the coordinates are a million times that size (the origin stays
// double; a float origin would be off by ~0.06 there).
TEST(QuadricFit, FloatGraphProjectsLikeTheFitFarFromTheOrigin) {
  const Eigen::Vector3d offset(1e6, -2e6, 5e5);
  auto sphere = make_sphere(1.0);
  std::mt19937_64 rng(14);
  std::vector<Eigen::Vector3d> pts = patch(*sphere, 0.9, 0.4, 0.05, 40, rng);
  for (auto& p : pts) p += offset;
  const Eigen::Vector3d centre = sphere->point(0.9, 0.4) + offset;
  const auto fit = QuadricFit::fit(pts, centre, (centre - offset).normalized(), INFINITY);
  ASSERT_TRUE(fit.ok());
  const QuadricGraph<float> compact(fit.graph());
  std::uniform_real_distribution<double> d(-0.05, 0.05);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p = centre + Eigen::Vector3d(d(rng), d(rng), d(rng));
    EXPECT_LT((compact.project(p) - fit.project(p)).norm(), 1e-7) << i;
    EXPECT_GT(compact.normal_at(p).dot(fit.normal_at(p)), 1 - 1e-12) << i;
  }
}

TEST(QuadricFit, RejectsAndSaysWhy) {
  std::vector<Eigen::Vector3d> few(5, Eigen::Vector3d::Zero());
  EXPECT_EQ(QuadricFit::fit(few, {0, 0, 0}, {0, 0, 1}, 1).rejection(), FitRejection::kTooFewPoints);
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 10; ++i) line.emplace_back(i, 2 * i, 0);
  EXPECT_EQ(QuadricFit::fit(line, {0, 0, 0}, {0, 0, 1}, 1).rejection(),
            FitRejection::kFlatPointSet);
  // A step: no quadric fits points on two parallel planes within a tiny tolerance.
  std::vector<Eigen::Vector3d> step;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) step.emplace_back(i, j, i < 3 ? 0.0 : 1.0);
  auto fit = QuadricFit::fit(step, {2.5, 2.5, 0.5}, {0, 0, 1}, 1e-3);
  EXPECT_EQ(fit.rejection(), FitRejection::kTooFarFromFit);
  EXPECT_GT(fit.max_residual(), 1e-3);
}

TEST(QuadricFit, ProjectionLandsOnTheFit) {
  auto sphere = make_sphere(1.0);
  std::mt19937_64 rng(13);
  auto pts = patch(*sphere, 0.2, 0.1, 0.05, 20, rng);
  Eigen::Vector3d centre = sphere->point(0.2, 0.1);
  auto fit = QuadricFit::fit(pts, centre, centre, INFINITY);
  Eigen::Vector3d off = centre * 1.01;
  EXPECT_NEAR(fit.vertical_distance(fit.project(off)), 0.0, 1e-12);
  EXPECT_NEAR((fit.project(off) - centre).norm(), 0.0, 1e-4);
}

}  // namespace
}  // namespace acsmesh
