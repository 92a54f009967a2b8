#pragma once
// Z-order (Morton) codes of points in a box: sorting by them puts points that are close in
// space mostly close in the order. 21 bits an axis, interleaved into 63.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>

namespace acsmesh {

class MortonCode {
 public:
  // Cells are cubes, the box's longest side split in 2^21 - 1.
  explicit MortonCode(const Eigen::AlignedBox3d& box) : lo_(box.min()) {
    const double extent = box.isEmpty() ? 0.0 : box.sizes().maxCoeff();
    scale_ = extent > 0 ? kCells / extent : 0.0;
  }
  std::uint64_t operator()(const Eigen::Vector3d& p) const {
    std::uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double cell = std::clamp((p[axis] - lo_[axis]) * scale_, 0.0, kCells);
      code |= spread_bits(static_cast<std::uint64_t>(cell)) << axis;
    }
    return code;
  }

 private:
  static constexpr int kBitsPerAxis = 21;
  static constexpr double kCells = static_cast<double>((1u << kBitsPerAxis) - 1);

  // The low 21 bits of x moved to every third bit.
  static std::uint64_t spread_bits(std::uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  }

  Eigen::Vector3d lo_;
  double scale_ = 0.0;
};

}  // namespace acsmesh
