#include "acsmesh/curve_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace acsmesh {
namespace {

std::vector<Eigen::Vector3d> arc(double radius, double from, double to, int n) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    double a = from + (to - from) * i / (n - 1);
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.3);
  }
  return pts;
}

TEST(CurveFit, CircularArcCurvatureWithinOnePercent) {
  // A 20-gon rim seen as 5 edges (90°) on each side of an edge, and shorter chains.
  for (int n : {4, 6, 8}) {
    double span = M_PI / 10 * (n - 1);
    auto pts = arc(2.0, 0.0, span, n);
    Eigen::Vector3d mid(2.0 * std::cos(span / 2), 2.0 * std::sin(span / 2), 0.3);
    CurveFit f = CurveFit::fit(pts, mid, 1e-9, 1.0);
    ASSERT_EQ(f.result(), CurveFitResult::kCurved) << n;
    EXPECT_NEAR(f.curvature(), 0.5, 0.5 * (n >= 6 ? 0.01 : 0.05)) << n;
    Eigen::Vector3d expected_tangent(-std::sin(span / 2), std::cos(span / 2), 0);
    EXPECT_GT(std::abs(f.tangent().dot(expected_tangent)), 0.999);
  }
}

TEST(CurveFit, StraightChainIsRecognised) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 5; ++i) line.emplace_back(i, 2.0 * i, -i);
  CurveFit f = CurveFit::fit(line, line[2], 1e-9, 1.0);
  EXPECT_EQ(f.result(), CurveFitResult::kStraight);
}

TEST(CurveFit, LongArcsAndShortChains) {
  auto pts = arc(1.0, 0.0, 1.5 * M_PI, 16);  // three quarters of a circle still fits
  CurveFit f = CurveFit::fit(pts, pts[7], 1e-9, 1.0);
  ASSERT_EQ(f.result(), CurveFitResult::kCurved);
  EXPECT_NEAR(f.curvature(), 1.0, 0.01);
  std::vector<Eigen::Vector3d> two{{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(CurveFit::fit(two, two[0], 1e-9, 1.0).result(), CurveFitResult::kTooFewPoints);
}

TEST(CurveFit, ZigZagIsTooFarFromAnySmoothFit) {
  std::vector<Eigen::Vector3d> zig;
  for (int i = 0; i < 9; ++i) zig.emplace_back(i, (i % 2) ? 0.4 : -0.4, 0);
  EXPECT_EQ(CurveFit::fit(zig, zig[4], 1e-3, 0.05).result(), CurveFitResult::kTooFarFromFit);
}

}  // namespace
}  // namespace acsmesh
