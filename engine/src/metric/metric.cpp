#include "acsmesh/metric.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <sstream>

namespace acsmesh {

namespace {

Eigen::Matrix3d symmetrized(const Eigen::Matrix3d& a) {
  return 0.5 * (a + a.transpose());
}

}  // namespace

std::string spd_problem(const Eigen::Matrix3d& a, double symmetry_tol) {
  if (!a.allFinite()) return "matrix has a NaN or infinite entry";
  const double scale = a.cwiseAbs().maxCoeff();
  if (scale == 0.0) return "matrix is zero";
  const double asym = (a - a.transpose()).cwiseAbs().maxCoeff();
  if (asym > symmetry_tol * scale) {
    std::ostringstream s;
    s << "matrix is not symmetric (|a_ij - a_ji| = " << asym << " for entries of size " << scale
      << ")";
    return s.str();
  }
  // Scale first so that tiny or huge metrics are judged by their shape only.
  // λmin > 1e-8 for certain when a − 1e-8·I passes the pivot test (its error is ~eps): sources
  // are validated one by one, and this spares an eigendecomposition each.
  const Eigen::Matrix3d shape = symmetrized(a) / scale;
  if (ldlt_pivots_positive(shape - 1e-8 * Eigen::Matrix3d::Identity())) return {};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(shape, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return "eigen solver did not converge";
  if (!(es.eigenvalues()(0) > 0.0)) {
    std::ostringstream s;
    s << "matrix is not positive definite (smallest eigenvalue " << es.eigenvalues()(0) * scale
      << ")";
    return s.str();
  }
  return {};
}

Metric Metric::from_length_form(const Eigen::Matrix3d& t) {
  // Values interpolated from symmetric node tensors are symmetric bit for bit, and then
  // symmetrizing would return the same bits: skip the work (batched queries pass every result
  // through here).
  if (t(0, 1) == t(1, 0) && t(0, 2) == t(2, 0) && t(1, 2) == t(2, 1)) return Metric(t);
  return Metric(symmetrized(t));
}

Metric Metric::from_tensor(const Eigen::Matrix3d& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(symmetrized(m));
  // Eigenvalues of M are known to about eps·λmax only: beyond an anisotropy of 1/sqrt(eps)
  // (~6.7e7) the smallest one may come out as 0 or negative. Floor it there instead of
  // returning NaN; such metrics should travel as sizes or length form instead.
  const double floor = es.eigenvalues()(2) * std::numeric_limits<double>::epsilon();
  const Eigen::Vector3d lambda = es.eigenvalues().cwiseMax(floor);
  const Eigen::Vector3d h = lambda.unaryExpr(&metric_length_from_eigenvalue);
  return from_sizes(h, es.eigenvectors());
}

Metric Metric::from_sizes(const Eigen::Vector3d& h, const Eigen::Matrix3d& r) {
  return Metric(symmetrized(r * h.asDiagonal() * r.transpose()));
}

Eigen::Matrix3d Metric::inverse_length_form() const {
  return inverse_length_form(frame());
}

Eigen::Matrix3d Metric::inverse_length_form(const MetricFrame& f) {
  const Eigen::Matrix3d inv =
      f.directions * f.sizes.cwiseInverse().asDiagonal() * f.directions.transpose();
  return symmetrized(inv);
}

Eigen::Matrix3d Metric::tensor() const {
  const MetricFrame f = frame();
  const Eigen::Vector3d lambda = f.sizes.unaryExpr(&metric_eigenvalue_from_length);
  return symmetrized(f.directions * lambda.asDiagonal() * f.directions.transpose());
}

MetricFrame Metric::frame() const {
  // The iterative solver (not computeDirect) is backward stable: sizes come out with an absolute
  // error of a few ulps of the largest size, which is all the stored T determines anyway.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(t_);
  MetricFrame f{es.eigenvalues(), es.eigenvectors()};
  if (f.directions.determinant() < 0.0) f.directions.col(2) = -f.directions.col(2);
  return f;
}

Eigen::Vector3d Metric::sizes() const {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(t_, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

}  // namespace acsmesh
