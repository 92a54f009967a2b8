#pragma once
// A symmetric 3×3 matrix kept as its six distinct entries. Every remesh vertex holds its T⁻¹
// (symmetric by construction, RemeshState::tinv_at): 48 bytes where a Matrix3d takes 72, on
// bunny_loop2's 557 k start vertices 13 MB at the remesh's memory peak.

#include <Eigen/Core>

#include <array>

namespace acsmesh::remesh_ops {

class SymmetricMatrix3d {
 public:
  SymmetricMatrix3d() : SymmetricMatrix3d(Eigen::Matrix3d::Identity()) {}
  // Keeps the lower triangle of m; m must be symmetric, or its upper triangle is lost.
  explicit SymmetricMatrix3d(const Eigen::Matrix3d& m)
      : e_{m(0, 0), m(1, 0), m(2, 0), m(1, 1), m(2, 1), m(2, 2)} {}

  // The whole matrix: the same values as the Matrix3d it was made from.
  Eigen::Matrix3d full() const {
    Eigen::Matrix3d m;
    m(0, 0) = e_[0];
    m(1, 0) = m(0, 1) = e_[1];
    m(2, 0) = m(0, 2) = e_[2];
    m(1, 1) = e_[3];
    m(2, 1) = m(1, 2) = e_[4];
    m(2, 2) = e_[5];
    return m;
  }
  // M·v, as full() * v (the same rounding).
  Eigen::Vector3d operator*(const Eigen::Vector3d& v) const { return full() * v; }
  // The entrywise mean of three, as (a + b + c) / 3 of the full matrices.
  static SymmetricMatrix3d mean(const SymmetricMatrix3d& a, const SymmetricMatrix3d& b,
                                const SymmetricMatrix3d& c) {
    std::array<double, 6> e;
    for (int i = 0; i < 6; ++i) e[i] = (a.e_[i] + b.e_[i] + c.e_[i]) / 3.0;
    return SymmetricMatrix3d(e);
  }

 private:
  explicit SymmetricMatrix3d(const std::array<double, 6>& e) : e_(e) {}

  std::array<double, 6> e_;  // (0,0), (1,0), (2,0), (1,1), (2,1), (2,2)
};

}  // namespace acsmesh::remesh_ops
