#pragma once
// Metric: an anisotropic size request at a point, stored in the length form
// T = M^(-1/2) = R·diag(h)·Rᵀ (DESIGN §4). h are the requested edge lengths along the principal
// directions (columns of R). The tensor form M = R·diag(1/h²)·Rᵀ is derived on demand: it squares
// the condition number, so T is what we keep (see docs/metric.md, "robustness").

#include <Eigen/Core>

#include <cmath>
#include <string>

namespace acsmesh {

// Eigenvalue of M for a requested length h (Omega_h spirit: the two forms meet here).
inline double metric_eigenvalue_from_length(double h) {
  return 1.0 / (h * h);
}
// Requested length for an eigenvalue λ of M.
inline double metric_length_from_eigenvalue(double lambda) {
  return 1.0 / std::sqrt(lambda);
}

// Principal sizes (ascending) and their unit directions (columns, right-handed) of a metric.
struct MetricFrame {
  Eigen::Vector3d sizes;       // h1 <= h2 <= h3
  Eigen::Matrix3d directions;  // column i is the direction of sizes[i]; det = +1
};

// True when the symmetric a is positive definite by the three pivots of its LDLᵀ
// factorization: closed form, no eigenvalue (whose closed form costs trigonometric calls).
// Cholesky is backward stable, so the answer is exact for a perturbation of a of norm ~eps·‖a‖.
// False for a non-finite a.
inline bool ldlt_pivots_positive(const Eigen::Matrix3d& a) {
  const double d0 = a(0, 0);
  if (!(d0 > 0.0)) return false;
  const double l10 = a(1, 0) / d0, l20 = a(2, 0) / d0;
  const double d1 = a(1, 1) - l10 * a(1, 0);
  if (!(d1 > 0.0)) return false;
  const double a21 = a(2, 1) - l20 * a(1, 0);
  const double d2 = a(2, 2) - l20 * a(2, 0) - a21 * a21 / d1;
  return d2 > 0.0;
}

// Why a matrix is not a valid metric (either form): empty when finite, symmetric within
// symmetry_tol·max|a_ij| and positive definite; otherwise a short reason for the user.
std::string spd_problem(const Eigen::Matrix3d& a, double symmetry_tol = 1e-10);

class Metric {
 public:
  // The unit metric (h = 1 in every direction).
  Metric() : t_(Eigen::Matrix3d::Identity()) {}

  // From the length form T (symmetrized). Precondition: spd_problem(t).empty().
  static Metric from_length_form(const Eigen::Matrix3d& t);
  // From the tensor M, exactly T = M^(-1/2) by eigendecomposition. Precondition: M SPD.
  // M cannot carry anisotropy beyond 1/sqrt(eps) ≈ 6.7e7 (its eigenvalues span the square);
  // the smallest eigenvalue is floored at eps·λmax so the result stays SPD.
  static Metric from_tensor(const Eigen::Matrix3d& m);
  // From sizes h along the orthonormal columns of r. Precondition: h > 0, r orthonormal.
  static Metric from_sizes(const Eigen::Vector3d& h, const Eigen::Matrix3d& r);
  // From sizes h1, h2, h3 along the orthonormal columns of r.
  static Metric from_sizes(double h1, double h2, double h3, const Eigen::Matrix3d& r) {
    return from_sizes(Eigen::Vector3d(h1, h2, h3), r);
  }
  // Isotropic metric asking for size h in every direction.
  static Metric isotropic(double h) { return Metric(h * Eigen::Matrix3d::Identity()); }

  // The stored length form T = M^(-1/2).
  const Eigen::Matrix3d& length_form() const { return t_; }
  // T⁻¹ = M^(1/2): maps a physical vector to metric space (|T⁻¹v| is its metric length).
  Eigen::Matrix3d inverse_length_form() const;
  // The same from a frame already computed (frame() of this metric gives the same bits).
  static Eigen::Matrix3d inverse_length_form(const MetricFrame& f);
  // The tensor M = T⁻² = R·diag(1/h²)·Rᵀ (computed from the eigendecomposition of T).
  Eigen::Matrix3d tensor() const;
  // Principal sizes ascending and their directions.
  MetricFrame frame() const;
  // Principal sizes ascending.
  Eigen::Vector3d sizes() const;

  // Why the stored T is not a valid metric; empty when it is.
  std::string problem() const { return spd_problem(t_); }

  friend bool operator==(const Metric& a, const Metric& b) { return a.t_ == b.t_; }

 private:
  explicit Metric(const Eigen::Matrix3d& t) : t_(t) {}
  Eigen::Matrix3d t_;
};

}  // namespace acsmesh
