#pragma once
// A symmetric 3×3 matrix kept as its six distinct entries in float, scaled by a power of two.
// Every remesh vertex holds its T⁻¹ (symmetric by construction, RemeshState::tinv_at): 28 bytes
// where a Matrix3d takes 72 and six doubles 48, on bunny_loop2's 557 k start vertices 13 MB at
// the remesh's memory peak. The power of two keeps the whole double range the engine admits
// (diagonals of 1e-64 to 1e64 give entries far outside float's): each entry keeps float's
// 24 bits relative to the largest, far finer than any length or α threshold needs.

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

namespace acsmesh::remesh_ops {

class PackedSymmetricMatrix3 {
 public:
  PackedSymmetricMatrix3() : PackedSymmetricMatrix3(Eigen::Matrix3d::Identity()) {}
  // Keeps the lower triangle of m; m must be symmetric, or its upper triangle is lost.
  explicit PackedSymmetricMatrix3(const Eigen::Matrix3d& m) {
    const std::array<double, 6> e = {m(0, 0), m(1, 0), m(2, 0), m(1, 1), m(2, 1), m(2, 2)};
    double largest = 0.0;
    for (double x : e) largest = std::max(largest, std::abs(x));
    int exponent = 0;
    if (std::isfinite(largest) && largest > 0) std::frexp(largest, &exponent);
    // Within the normal doubles' exponents, so that full() can build 2^exponent from its bits.
    exponent = std::clamp(exponent, -1021, 1023);
    exponent_ = static_cast<std::int16_t>(exponent);
    // Exact: a power of two only moves the exponent (entries 2^-149 below the largest flush).
    for (int i = 0; i < 6; ++i) e_[i] = static_cast<float>(std::ldexp(e[i], -exponent));
  }

  // The whole matrix, each entry within 2^-24 of the largest entry of the one it was made from.
  Eigen::Matrix3d full() const {
    const double s = scale();
    Eigen::Matrix3d m;
    m(0, 0) = s * e_[0];
    m(1, 0) = m(0, 1) = s * e_[1];
    m(2, 0) = m(0, 2) = s * e_[2];
    m(1, 1) = s * e_[3];
    m(2, 1) = m(1, 2) = s * e_[4];
    m(2, 2) = s * e_[5];
    return m;
  }
  // full() * v to rounding, with the power of two last (exact) and without forming full().
  Eigen::Vector3d operator*(const Eigen::Vector3d& v) const {
    const double x = v.x(), y = v.y(), z = v.z();
    const double a = e_[0], b = e_[1], c = e_[2], d = e_[3], e = e_[4], f = e_[5];
    return scale() *
           Eigen::Vector3d(a * x + b * y + c * z, b * x + d * y + e * z, c * x + e * y + f * z);
  }
  // The mean of three, in double.
  static Eigen::Matrix3d mean(const PackedSymmetricMatrix3& a, const PackedSymmetricMatrix3& b,
                              const PackedSymmetricMatrix3& c) {
    return (a.full() + b.full() + c.full()) / 3.0;
  }

 private:
  // 2^exponent_ from its bits: std::ldexp is a library call, and this runs for every metric
  // length and α the remesh computes.
  double scale() const {
    return std::bit_cast<double>(static_cast<std::uint64_t>(exponent_ + 1023) << 52);
  }

  std::array<float, 6> e_{};  // (0,0), (1,0), (2,0), (1,1), (2,1), (2,2), times 2^-exponent_
  std::int16_t exponent_ = 0;
};

}  // namespace acsmesh::remesh_ops
