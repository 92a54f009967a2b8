// Queries: integer descent from the root cell to the leaf, then trilinear interpolation of T
// in the leaf or, next to finer leaves, in the octant of its virtual subdivision (continuous
// across levels, see docs/control-space.md "continuity").

#include <stdexcept>

#include "acsmesh/metric_interpolation.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "octree_data.hpp"

namespace acsmesh {

namespace {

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
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d g = d.to_lattice(p[i]);
    out[i] = Metric::from_length_form(d.value_in_leaf(d.locate(g), g));
  }
}

}  // namespace acsmesh
