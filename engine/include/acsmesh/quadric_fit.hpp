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

// A quadric height field over a frame: z = c·(1, x, y, xy, xx, yy) in coordinates centred at
// the origin, along (e1, e2, n) with e1 = e2 × n, and divided by the scale. The frame and
// coefficients are stored as Real and evaluated in double: float keeps the reference's patches
// small (one per group of input polygons, 247 k on bunny_loop2), rounding them by ~1e-7 of a
// patch's size. The origin and scale stay double, so meshes far from the origin keep their
// precision.
template <typename Real>
class QuadricGraph {
 public:
  QuadricGraph() = default;
  QuadricGraph(const Eigen::Vector3d& origin, const Eigen::Vector3d& e2, const Eigen::Vector3d& n,
               double scale, const std::array<double, 6>& c);
  // The same graph with its frame and coefficients rounded to Real.
  template <typename Other>
  explicit QuadricGraph(const QuadricGraph<Other>& g);

  // Principal curvatures of the quadric at the point above (or below) p on its plane.
  PrincipalCurvatures curvatures_at(const Eigen::Vector3d& p) const;
  // The unit normal there alone: curvatures_at(p).normal bit for bit, without the eigen solve
  // (projections onto patches ask for nothing else).
  Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const;
  // Point of the quadric over the plane projection of p (projection along the frame normal).
  Eigen::Vector3d project(const Eigen::Vector3d& p) const;
  // Distance of p to the quadric measured along the frame normal.
  double vertical_distance(const Eigen::Vector3d& p) const;
  Eigen::Vector3d normal() const { return n_.template cast<double>(); }
  // p's coordinates in the frame, divided by the scale.
  Eigen::Vector3d local(const Eigen::Vector3d& p) const;

 private:
  template <typename>
  friend class QuadricGraph;
  using Vector3 = Eigen::Matrix<Real, 3, 1>;

  Eigen::Vector3d e2() const { return e2_.template cast<double>(); }
  // First frame axis, not stored: exactly e2 × n.
  Eigen::Vector3d e1() const { return e2().cross(normal()); }
  double height(double x, double y) const;
  double c(int k) const { return static_cast<double>(c_[static_cast<std::size_t>(k)]); }
  // First derivatives of the height at frame point (x, y); scale free.
  Eigen::Vector2d slopes(double x, double y) const {
    return {c(1) + c(3) * y + 2 * c(4) * x, c(2) + c(3) * x + 2 * c(5) * y};
  }
  // Unit normal of the graph where its slopes are g.
  Eigen::Vector3d graph_normal(const Eigen::Vector2d& g) const {
    return (normal() - g.x() * e1() - g.y() * e2()).normalized();
  }

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double scale_ = 1.0;
  Vector3 e2_ = Vector3::UnitY(), n_ = Vector3::UnitZ();
  std::array<Real, 6> c_{};  // 1, x, y, xy, xx, yy
};

template <typename Real>
template <typename Other>
QuadricGraph<Real>::QuadricGraph(const QuadricGraph<Other>& g)
    : origin_(g.origin_),
      scale_(g.scale_),
      e2_(g.e2_.template cast<Real>()),
      n_(g.n_.template cast<Real>()) {
  for (std::size_t k = 0; k < 6; ++k) c_[k] = static_cast<Real>(g.c_[k]);
}

extern template class QuadricGraph<double>;
extern template class QuadricGraph<float>;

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
  // The fitted quadric (meaningful when ok()).
  const QuadricGraph<double>& graph() const { return graph_; }

  PrincipalCurvatures curvatures_at(const Eigen::Vector3d& p) const {
    return graph_.curvatures_at(p);
  }
  Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const { return graph_.normal_at(p); }
  Eigen::Vector3d project(const Eigen::Vector3d& p) const { return graph_.project(p); }
  double vertical_distance(const Eigen::Vector3d& p) const { return graph_.vertical_distance(p); }
  Eigen::Vector3d normal() const { return graph_.normal(); }

 private:
  FitRejection rejection_ = FitRejection::kTooFewPoints;
  QuadricGraph<double> graph_;
  double max_residual_ = 0.0;
};

}  // namespace acsmesh
