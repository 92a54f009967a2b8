#include "acsmesh/metric_nonconformity.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "fast_path_condition.hpp"

namespace acsmesh {

namespace {

// δ on the length forms from T and cofactor T⁻¹ directly, for well-conditioned metrics (INT
// insertion decides every split with it): no eigendecomposition, and the products T⁻¹·T are
// scale free, so nothing needs rescaling.
double delta_of_length_forms(const Eigen::Matrix3d& ta, const Eigen::Matrix3d& ta_inv,
                             const Eigen::Matrix3d& tb, const Eigen::Matrix3d& tb_inv) {
  const Eigen::Matrix3d r = ta_inv * tb + tb_inv * ta - 2.0 * Eigen::Matrix3d::Identity();
  return r.norm();
}

// ‖A⁻¹B + B⁻¹A − 2I‖_F with A = R1·diag(h1^p)·R1ᵀ, B = R2·diag(h2^p)·R2ᵀ (p = 1 for T, −2 for
// M). The Frobenius norm is not similarity invariant, so the products are formed as defined;
// only the common scale is removed first (δ is scale free) to keep powers of h in range.
double delta(const Metric& a, const Metric& b, double p) {
  if (a == b) return 0.0;
  if (p == 1.0) {
    const Eigen::Matrix3d ta_inv = a.length_form().inverse();
    const Eigen::Matrix3d tb_inv = b.length_form().inverse();
    if (well_conditioned(a.length_form(), ta_inv) && well_conditioned(b.length_form(), tb_inv)) {
      return delta_of_length_forms(a.length_form(), ta_inv, b.length_form(), tb_inv);
    }
  }
  const MetricFrame fa = a.frame();
  const MetricFrame fb = b.frame();
  const double s =
      1.0 / std::sqrt(std::max(fa.sizes(2), fb.sizes(2)) * std::min(fa.sizes(0), fb.sizes(0)));
  const Eigen::Vector3d pa = (s * fa.sizes).array().pow(p);
  const Eigen::Vector3d pb = (s * fb.sizes).array().pow(p);
  const Eigen::Matrix3d& ra = fa.directions;
  const Eigen::Matrix3d& rb = fb.directions;
  const Eigen::Matrix3d x_a = ra * pa.asDiagonal() * ra.transpose();
  const Eigen::Matrix3d x_b = rb * pb.asDiagonal() * rb.transpose();
  const Eigen::Matrix3d inv_a = ra * pa.cwiseInverse().asDiagonal() * ra.transpose();
  const Eigen::Matrix3d inv_b = rb * pb.cwiseInverse().asDiagonal() * rb.transpose();
  const Eigen::Matrix3d r = inv_a * x_b + inv_b * x_a - 2.0 * Eigen::Matrix3d::Identity();
  return r.norm();
}

}  // namespace

double nonconformity_tensor(const Metric& a, const Metric& b) {
  return delta(a, b, -2.0);
}

double nonconformity_length_form(const Metric& a, const Metric& b) {
  return delta(a, b, 1.0);
}

}  // namespace acsmesh
