#include "acsmesh/curve_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>

namespace acsmesh {

const char* to_string(CurveFitResult result) {
  switch (result) {
    case CurveFitResult::kCurved:
      return "curved";
    case CurveFitResult::kStraight:
      return "straight";
    case CurveFitResult::kTooFewPoints:
      return "too_few_points";
    case CurveFitResult::kTooFarFromFit:
      return "too_far_from_fit";
  }
  return "unknown";
}

CurveFit CurveFit::fit(std::span<const Eigen::Vector3d> chain, const Eigen::Vector3d& at,
                       double straight_tolerance, double fit_tolerance, int max_degree) {
  CurveFit f;
  const std::size_t n = chain.size();
  if (n < 3) return f;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : chain) centroid += p;
  centroid /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : chain) cov += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
  const Eigen::Vector3d a = pca.eigenvectors().col(2);  // principal direction

  double line_dev = 0.0, extent = 0.0;
  for (const auto& p : chain) {
    Eigen::Vector3d d = p - centroid;
    extent = std::max(extent, std::abs(d.dot(a)));
    line_dev = std::max(line_dev, (d - d.dot(a) * a).norm());
  }
  if (line_dev <= straight_tolerance || !(extent > 0)) {
    f.result_ = CurveFitResult::kStraight;
    f.tangent_ = a;
    return f;
  }

  // Parametrize by cumulative chord length (close to arc length), centred at the evaluation
  // point: a circular arc is then an entire function of the parameter, so low-degree
  // polynomials stay accurate over long arcs, unlike a graph over the chord direction.
  std::vector<double> s(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + (chain[i] - chain[i - 1]).norm();
  double s0 = 0.0, best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector3d seg = chain[i + 1] - chain[i];
    const double len2 = seg.squaredNorm();
    const double w = len2 > 0 ? std::clamp((at - chain[i]).dot(seg) / len2, 0.0, 1.0) : 0.0;
    const double d = (chain[i] + w * seg - at).squaredNorm();
    if (d < best) {
      best = d;
      s0 = s[i] + w * std::sqrt(len2);
    }
  }
  const double scale = std::max(s0, s[n - 1] - s0);
  if (!(scale > 0)) {
    f.result_ = CurveFitResult::kTooFewPoints;
    return f;
  }
  // Degree up to 6 (a 270° arc is then within 1 % in curvature), leaving at least one degree
  // of freedom for the residual check.
  const int degree =
      std::clamp(static_cast<int>(n >= 4 ? n - 2 : 2), 2, std::clamp(max_degree, 2, 6));
  Eigen::MatrixXd vander(static_cast<Eigen::Index>(n), degree + 1);
  Eigen::MatrixXd xyz(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    const double u = (s[i] - s0) / scale;
    double power = 1.0;
    for (int k = 0; k <= degree; ++k, power *= u) vander(row, k) = power;
    xyz.row(row) = ((chain[i] - centroid) / scale).transpose();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(vander);
  const Eigen::MatrixXd coef = qr.solve(xyz);
  double residual = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    residual = std::max(residual, (vander.row(row) * coef - xyz.row(row)).norm() * scale);
  }
  f.max_residual_ = residual;
  f.degree_ = degree;
  if (!(residual <= fit_tolerance)) {
    f.result_ = CurveFitResult::kTooFarFromFit;
    return f;
  }
  // At u = 0: r' = c1, r'' = 2 c2 (scaled units); κ = |r' × r''| / |r'|³, divided by the scale.
  const Eigen::Vector3d d1 = coef.row(1).transpose();
  const Eigen::Vector3d d2 = 2.0 * coef.row(2).transpose();
  const double speed = d1.norm();
  f.curvature_ = d1.cross(d2).norm() / (speed * speed * speed) / scale;
  f.tangent_ = d1 / speed;
  f.result_ = CurveFitResult::kCurved;
  return f;
}

}  // namespace acsmesh
