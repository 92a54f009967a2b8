#pragma once
// Local surface approximation (paper §4.1.1): a least-squares quadric z = f(1, x, y, xy, xx, yy)
// over a reference plane found by PCA, in centred and scaled coordinates so that the normal
// equations stay well conditioned at any mesh scale.

#include <array>
#include <span>

#include <Eigen/Core>

#include "acsmesh/principal_curvatures.hpp"

namespace acsmesh {

enum class FitRejection {
  kNone = 0,
  kTooFewPoints,    // fewer than 6 points
  kFlatPointSet,    // the points do not span a plane (PCA second eigenvalue ~ 0)
  kIllConditioned,  // the least-squares system is rank deficient
  kTooFarFromFit,   // a point lies farther from the quadric than the tolerance
  kNonFinite,       // NaN/Inf in the input or the solution
};
constexpr int kFitRejectionCount = 6;
const char* to_string(FitRejection reason);

class QuadricFit {
 public:
  // Fits the points in a frame centred at `origin`; `reference_normal` orients the frame (the
  // fit normal points to the same side). `tolerance` bounds the max point-to-quadric distance
  // (in model units); +inf accepts any residual.
  static QuadricFit fit(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& reference_normal, double tolerance);

  bool ok() const { return rejection_ == FitRejection::kNone; }
  FitRejection rejection() const { return rejection_; }
  double max_residual() const { return max_residual_; }

  // Principal curvatures of the quadric at the point above (or below) p on its plane.
  PrincipalCurvatures curvatures_at(const Eigen::Vector3d& p) const;
  // The unit normal there alone: curvatures_at(p).normal bit for bit, without the eigen solve
  // (projections onto patches ask for nothing else).
  Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const;
  // Point of the quadric over the plane projection of p (projection along the fit normal).
  Eigen::Vector3d project(const Eigen::Vector3d& p) const;
  // Distance of p to the quadric measured along the fit normal.
  double vertical_distance(const Eigen::Vector3d& p) const;
  const Eigen::Vector3d& normal() const { return n_; }

 private:
  Eigen::Vector3d local(const Eigen::Vector3d& p) const;  // scaled (x, y, z) in the frame
  double height(double x, double y) const;
  // First derivatives of the height at frame point (x, y); scale free.
  Eigen::Vector2d slopes(double x, double y) const {
    return {c_[1] + c_[3] * y + 2 * c_[4] * x, c_[2] + c_[3] * x + 2 * c_[5] * y};
  }
  // Unit normal of the graph where its slopes are g.
  Eigen::Vector3d graph_normal(const Eigen::Vector2d& g) const {
    return (n_ - g.x() * e1() - g.y() * e2_).normalized();
  }
  // First frame axis, not stored: the fit sets it to exactly e2 × n, and the reference keeps
  // one fit per input polygon (24 bytes each saved).
  Eigen::Vector3d e1() const { return e2_.cross(n_); }

  FitRejection rejection_ = FitRejection::kTooFewPoints;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d e2_ = Eigen::Vector3d::UnitY(), n_ = Eigen::Vector3d::UnitZ();
  double scale_ = 1.0;
  std::array<double, 6> c_{};  // 1, x, y, xy, xx, yy
  double max_residual_ = 0.0;
};

}  // namespace acsmesh
