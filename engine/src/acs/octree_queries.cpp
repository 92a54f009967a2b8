// Queries: integer descent from the root cell to the leaf, then trilinear interpolation of T
// in the leaf or, next to finer leaves, in the octant of its virtual subdivision (continuous
// across levels, see docs/control-space.md "continuity").

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>

#include "acsmesh/metric_interpolation.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "octree_data.hpp"

namespace acsmesh {

namespace {

// The 10 low bits of v spread to every third bit (Morton interleaving).
std::uint64_t spread_bits(std::uint32_t v) {
  std::uint64_t x = v & 1023u;
  x = (x | (x << 16)) & 0x030000FFull;
  x = (x | (x << 8)) & 0x0300F00Full;
  x = (x | (x << 4)) & 0x030C30C3ull;
  x = (x | (x << 2)) & 0x09249249ull;
  return x;
}

Metric log_euclidean_at(const acs::OctreeData& d, const Eigen::Vector3d& p) {
  const Eigen::Vector3d g = d.to_lattice(p);
  std::array<Eigen::Matrix3d, 8> values;
  std::array<double, 8> weights;
  d.stencil_in_leaf(d.locate(g), g, values, weights);
  std::array<Metric, 8> m;
  for (int i = 0; i < 8; ++i) m[i] = Metric::from_length_form(values[i]);
  // Trilinear weights sum to 1 up to rounding; renormalise so the blend's check holds exactly.
  double sum = 0.0;
  for (double w : weights) sum += w;
  for (double& w : weights) w /= sum;
  return interpolate_log_euclidean(m, weights);
}

}  // namespace

Eigen::Matrix3d OctreeControlSpace::length_form_at(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d g = d_->to_lattice(p);
  return d_->value_in_leaf(d_->locate(g), g);
}

std::int64_t OctreeControlSpace::leaf_at(const Eigen::Vector3d& p) const {
  return d_->locate(d_->to_lattice(p));
}

Eigen::Matrix3d OctreeControlSpace::length_form_in_leaf(std::int64_t leaf,
                                                        const Eigen::Vector3d& p) const {
  if (leaf < 0 || leaf >= static_cast<std::int64_t>(d_->cells.size()) ||
      !d_->is_leaf(static_cast<std::int32_t>(leaf))) {
    throw std::invalid_argument("OctreeControlSpace::length_form_in_leaf: not a leaf id");
  }
  return d_->value_in_leaf(static_cast<std::int32_t>(leaf), d_->to_lattice(p));
}

Metric OctreeControlSpace::metric_at(const Eigen::Vector3d& p, InterpolationMode mode) const {
  if (mode == InterpolationMode::kLogEuclidean) return log_euclidean_at(*d_, p);
  return Metric::from_length_form(length_form_at(p));
}

void OctreeControlSpace::metric_at(std::span<const Eigen::Vector3d> p, std::span<Metric> out,
                                   InterpolationMode mode) const {
  if (p.size() != out.size()) {
    throw std::invalid_argument("OctreeControlSpace::metric_at: points and output differ in size");
  }
  if (mode == InterpolationMode::kLogEuclidean) {
    for (std::size_t i = 0; i < p.size(); ++i) out[i] = log_euclidean_at(*d_, p[i]);
    return;
  }
  const acs::OctreeData& d = *d_;
  const std::size_t n = p.size();
  // Small batches: sorting would cost more than the cache misses it saves.
  if (n < 512 || n > 0xffffffffu) {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d g = d.to_lattice(p[i]);
      out[i] = Metric::from_length_form(d.value_in_leaf(d.locate(g), g));
    }
    return;
  }
  // Visit the points in Morton order (10 bits per axis, one LSD radix sort of 3 passes) so that
  // consecutive queries share leaves and nodes in cache, then scatter the results back. Only
  // the keys are buffered (16 bytes a point, uninitialised): a one-shot call pays a page fault
  // per fresh 4 KiB (~12 us on this VM), so the lattice points are recomputed from p rather
  // than buffered (24 bytes a point; that buffer cost ~40 ms of a 0.2 s call). The keys only
  // order the work, so they come from a multiply instead of to_lattice's divisions.
  const auto scratch = std::make_unique_for_overwrite<std::uint64_t[]>(2 * n);
  std::uint64_t* order = scratch.get();
  std::uint64_t* tmp = order + n;
  const double scale =
      1023.0 / static_cast<double>(std::max({d.extent[0], d.extent[1], d.extent[2]}));
  const Eigen::Vector3d lo = d.box.min();
  const Eigen::Vector3d key_scale = scale * d.unit.cwiseInverse();
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t m = 0;
    for (int k = 0; k < 3; ++k) {
      const double v = (p[i](k) - lo(k)) * key_scale(k);
      // NaN and points outside the box clamp like to_lattice does.
      const auto c = static_cast<std::uint32_t>(v > 0.0 ? (v < 1023.0 ? v : 1023.0) : 0.0);
      m |= spread_bits(c) << k;
    }
    order[i] = (m << 32) | i;
  }
  for (int pass = 0; pass < 3; ++pass) {
    const int shift = 32 + 10 * pass;
    std::array<std::uint32_t, 1025> count{};
    for (std::size_t i = 0; i < n; ++i) ++count[((order[i] >> shift) & 1023u) + 1];
    for (int b = 0; b < 1024; ++b) count[b + 1] += count[b];
    for (std::size_t i = 0; i < n; ++i) tmp[count[(order[i] >> shift) & 1023u]++] = order[i];
    std::swap(order, tmp);
  }
  // Descend from the deepest cell the point shares with the previous one: in Morton order
  // that is usually the leaf itself or its parent, so most queries cost no descent at all.
  // Points go in blocks: locate the block's leaves first (the packed child array stays in
  // cache) and prefetch their cells, then prefetch their corner nodes and the output slots,
  // then interpolate; the random reads and writes of a block overlap instead of stalling one
  // after the other (measured 1.3x on random points; a deeper pipeline was slower).
  constexpr std::size_t kBlock = 32;
  std::array<std::int32_t, acs::kMaxLevels + 1> path{};
  std::array<std::int32_t, kBlock> leaves{};
  std::array<Eigen::Vector3d, kBlock> gb;
  std::int32_t leaf = -1;
  int leaf_level = 0;
  std::uint32_t prev[3] = {0, 0, 0};
  for (std::size_t j0 = 0; j0 < n; j0 += kBlock) {
    const std::size_t m = std::min(kBlock, n - j0);
    for (std::size_t b = 0; b < m; ++b) {
      const std::size_t j = j0 + b;
      if (j + kBlock < n) __builtin_prefetch(&p[order[j + kBlock] & 0xffffffffu]);
      const Eigen::Vector3d& gi = gb[b] = d.to_lattice(p[order[j] & 0xffffffffu]);
      std::uint32_t q[3];
      for (int k = 0; k < 3; ++k) {
        const auto c = static_cast<std::uint32_t>(gi(k));
        q[k] = c < d.extent[k] ? c : d.extent[k] - 1;
      }
      const std::uint32_t diff = (q[0] ^ prev[0]) | (q[1] ^ prev[1]) | (q[2] ^ prev[2]);
      if (leaf < 0 || (diff >> (acs::kMaxLevels - leaf_level)) != 0) {
        int level = 0;
        std::int32_t start;
        if (leaf < 0 || (diff >> acs::kMaxLevels) != 0) {
          start = d.root_of(q[0], q[1], q[2]);
          path[0] = start;
        } else {
          // Highest differing bit b: the octant choices above level 14 - b are shared.
          level = acs::kMaxLevels - std::bit_width(diff);
          start = path[level];
        }
        leaf = d.descend(start, level, q[0], q[1], q[2], path.data());
        leaf_level = level;
        __builtin_prefetch(&d.cells[leaf]);
      }
      prev[0] = q[0];
      prev[1] = q[1];
      prev[2] = q[2];
      leaves[b] = leaf;
    }
    for (std::size_t b = 0; b < m; ++b) {
      __builtin_prefetch(&out[order[j0 + b] & 0xffffffffu], 1);
      if (b > 0 && leaves[b] == leaves[b - 1]) continue;
      const acs::Cell& c = d.cells[leaves[b]];
      if (c.sub >= 0) {
        const char* sd = reinterpret_cast<const char*>(&d.subdiv[c.sub]);
        __builtin_prefetch(sd);
        __builtin_prefetch(sd + 64);
        __builtin_prefetch(sd + sizeof(acs::Subdivision) - 1);
      }
      for (std::int32_t nd : c.corner) {
        const char* t = reinterpret_cast<const char*>(d.t[nd].data());
        __builtin_prefetch(t);
        __builtin_prefetch(t + sizeof(Eigen::Matrix3d) - 1);
      }
    }
    for (std::size_t b = 0; b < m; ++b) {
      const auto i = static_cast<std::size_t>(order[j0 + b] & 0xffffffffu);
      out[i] = Metric::from_length_form(d.value_in_leaf(leaves[b], gb[b]));
    }
  }
}

}  // namespace acsmesh
