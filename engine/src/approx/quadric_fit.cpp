#include "acsmesh/quadric_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace acsmesh {

const char* to_string(FitRejection reason) {
  switch (reason) {
    case FitRejection::kNone:
      return "accepted";
    case FitRejection::kTooFewPoints:
      return "too_few_points";
    case FitRejection::kFlatPointSet:
      return "flat_point_set";
    case FitRejection::kIllConditioned:
      return "ill_conditioned";
    case FitRejection::kTooFarFromFit:
      return "too_far_from_fit";
    case FitRejection::kNonFinite:
      return "non_finite";
  }
  return "unknown";
}

template <typename Real>
QuadricGraph<Real>::QuadricGraph(const Eigen::Vector3d& origin, const Eigen::Vector3d& e2,
                                 const Eigen::Vector3d& n, double scale,
                                 const std::array<double, 6>& c)
    : origin_(origin), scale_(scale), e2_(e2.cast<Real>()), n_(n.cast<Real>()) {
  for (std::size_t k = 0; k < 6; ++k) c_[k] = static_cast<Real>(c[k]);
}

template <typename Real>
Eigen::Vector3d QuadricGraph<Real>::local(const Eigen::Vector3d& p) const {
  Eigen::Vector3d d = (p - origin_) / scale_;
  return {d.dot(e1()), d.dot(e2()), d.dot(normal())};
}

template <typename Real>
double QuadricGraph<Real>::height(double x, double y) const {
  return c(0) + c(1) * x + c(2) * y + c(3) * x * y + c(4) * x * x + c(5) * y * y;
}

template <typename Real>
double QuadricGraph<Real>::vertical_distance(const Eigen::Vector3d& p) const {
  Eigen::Vector3d l = local(p);
  return std::abs(l.z() - height(l.x(), l.y())) * scale_;
}

template <typename Real>
Eigen::Vector3d QuadricGraph<Real>::project(const Eigen::Vector3d& p) const {
  Eigen::Vector3d l = local(p);
  double z = height(l.x(), l.y());
  return origin_ + scale_ * (l.x() * e1() + l.y() * e2() + z * normal());
}

template <typename Real>
Eigen::Vector3d QuadricGraph<Real>::normal_at(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d l = local(p);
  return graph_normal(slopes(l.x(), l.y()));
}

template <typename Real>
PrincipalCurvatures QuadricGraph<Real>::curvatures_at(const Eigen::Vector3d& p) const {
  Eigen::Vector3d l = local(p);
  const double x = l.x(), y = l.y();
  // Derivatives of the height in model units: first derivatives are scale free, second
  // derivatives carry 1/scale.
  const Eigen::Vector2d g = slopes(x, y);
  const double fx = g.x(), fy = g.y();
  const double fxx = 2 * c(4) / scale_, fxy = c(3) / scale_, fyy = 2 * c(5) / scale_;
  const double w = std::sqrt(1 + fx * fx + fy * fy);
  Eigen::Matrix2d first, second;
  first << 1 + fx * fx, fx * fy, fx * fy, 1 + fy * fy;
  second << fxx / w, fxy / w, fxy / w, fyy / w;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> solver(second, first);
  const Eigen::Vector2d k = solver.eigenvalues();
  const Eigen::Matrix2d v = solver.eigenvectors();
  const int major = std::abs(k(0)) >= std::abs(k(1)) ? 0 : 1;
  // Tangent vectors of the Monge patch, mapped to model space.
  const Eigen::Vector3d e1 = this->e1(), e2 = this->e2(), n = normal();
  const Eigen::Vector3d rx = e1 + fx * n, ry = e2 + fy * n;
  PrincipalCurvatures pc;
  pc.k1 = k(major);
  pc.k2 = k(1 - major);
  pc.normal = graph_normal(g);
  pc.d1 = (v(0, major) * rx + v(1, major) * ry).normalized();
  pc.d2 = pc.normal.cross(pc.d1).normalized();
  return pc;
}

template class QuadricGraph<double>;
template class QuadricGraph<float>;

QuadricFit QuadricFit::fit(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& origin,
                           const Eigen::Vector3d& reference_normal, double tolerance) {
  QuadricFit q;
  if (points.size() < 6) {
    q.rejection_ = FitRejection::kTooFewPoints;
    return q;
  }
  // Reference plane by PCA of the points around their centroid.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double radius = 0.0;
  for (const auto& p : points) {
    Eigen::Vector3d d = p - centroid;
    cov += d * d.transpose();
    radius = std::max(radius, (p - origin).norm());
  }
  if (!cov.allFinite() || !std::isfinite(radius)) {
    q.rejection_ = FitRejection::kNonFinite;
    return q;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
  const Eigen::Vector3d ev = pca.eigenvalues();  // ascending
  if (!(radius > 0) || ev(1) <= 1e-12 * ev(2)) {
    q.rejection_ = FitRejection::kFlatPointSet;
    return q;
  }
  Eigen::Vector3d n = pca.eigenvectors().col(0);
  if (n.dot(reference_normal) < 0) n = -n;
  const Eigen::Vector3d e2 = n.cross(pca.eigenvectors().col(2)).normalized();  // e1 = e2 × n
  const QuadricGraph<double> frame(origin, e2, n, radius, {});

  // Least squares in scaled coordinates: unknowns of similar magnitude, so the 6×6 normal
  // equations stay well conditioned and no per-face heap allocation is needed.
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d l = frame.local(p);
    Eigen::Matrix<double, 6, 1> row;
    row << 1.0, l.x(), l.y(), l.x() * l.y(), l.x() * l.x(), l.y() * l.y();
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
    atb += row * l.z();
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(ata);
  // Rank deficiency (e.g. all points on two lines) shows as a vanishing pivot.
  const Eigen::Matrix<double, 6, 1> pivots = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || pivots.minCoeff() <= 1e-12 * pivots.maxCoeff()) {
    q.rejection_ = FitRejection::kIllConditioned;
    return q;
  }
  const Eigen::Matrix<double, 6, 1> c = ldlt.solve(atb);
  if (!c.allFinite()) {
    q.rejection_ = FitRejection::kNonFinite;
    return q;
  }
  std::array<double, 6> coefficients;
  for (int k = 0; k < 6; ++k) coefficients[static_cast<std::size_t>(k)] = c(k);
  q.graph_ = QuadricGraph<double>(origin, e2, n, radius, coefficients);
  double max_res = 0.0;
  for (const auto& p : points) max_res = std::max(max_res, q.vertical_distance(p));
  q.max_residual_ = max_res;
  q.rejection_ = max_res <= tolerance ? FitRejection::kNone : FitRejection::kTooFarFromFit;
  return q;
}

}  // namespace acsmesh
