#pragma once
// Local curve approximation (paper §4.1.4): an ordered chain of points along a boundary or
// sharp edge is tested for straightness and otherwise approximated by polynomials over its
// chord length, giving the curve's curvature and tangent where it is evaluated.

#include <span>

#include <Eigen/Core>

namespace acsmesh {

enum class CurveFitResult {
  kCurved = 0,     // fitted; curvature() and tangent() are valid
  kStraight,       // all points within the straightness tolerance of a line
  kTooFewPoints,   // fewer than 3 points
  kTooFarFromFit,  // a point lies farther from the fitted curve than the tolerance
};
const char* to_string(CurveFitResult result);

class CurveFit {
 public:
  // Fits the chain (ordered along the curve) and evaluates where `at` projects onto it.
  // straight_tolerance: max distance to the best line (model units) for a straight chain;
  // fit_tolerance: max distance of a point to the fitted polynomial curve; max_degree: up to 6
  // follows exact curves over long arcs, 2 smooths noisy chains (least squares, 3 unknowns).
  static CurveFit fit(std::span<const Eigen::Vector3d> chain, const Eigen::Vector3d& at,
                      double straight_tolerance, double fit_tolerance, int max_degree = 6);

  CurveFitResult result() const { return result_; }
  double curvature() const { return curvature_; }
  const Eigen::Vector3d& tangent() const { return tangent_; }
  int degree() const { return degree_; }
  double max_residual() const { return max_residual_; }

 private:
  CurveFitResult result_ = CurveFitResult::kTooFewPoints;
  double curvature_ = 0.0;
  Eigen::Vector3d tangent_ = Eigen::Vector3d::UnitX();
  int degree_ = 0;
  double max_residual_ = 0.0;
};

}  // namespace acsmesh
