#pragma once
// UniformGridControlSpace: a deliberately simple second ControlSpace — n×n×n nodes over the
// same box as the octree, trilinear on T, INT by intersecting each source into its cell's 8
// nodes, AVE by IDW binning, the same heap gradation over grid edges. Written independently of
// the octree so that tests can use it as an oracle on smooth fields.

#include <vector>

#include "acsmesh/control_space.hpp"

namespace acsmesh {

class UniformGridControlSpace final : public ControlSpace {
 public:
  // resolution nodes per axis (>= 2, <= 512) over control_space_box(bbox, params.box_margin),
  // all holding the maximum metric. InputError for invalid parameters, box or resolution.
  UniformGridControlSpace(const Eigen::AlignedBox3d& bbox, const ControlSpaceParameters& params,
                          int resolution);

  Metric metric_at(const Eigen::Vector3d& p,
                   InterpolationMode mode = InterpolationMode::kLinear) const override;
  void metric_at(std::span<const Eigen::Vector3d> p, std::span<Metric> out,
                 InterpolationMode mode = InterpolationMode::kLinear) const override;
  ControlSpaceUpdateReport build(std::span<const MetricSource> sources,
                                 BuildMethod method) override;
  ControlSpaceUpdateReport update(std::span<const MetricSource> sources,
                                  bool smooth = true) override;
  ControlSpaceUpdateReport smooth() override;
  ControlSpaceStats stats() const override;
  void for_each_leaf(const std::function<void(const ControlSpaceLeaf&)>& f) const override;
  void for_each_node(const std::function<void(std::int64_t, const Eigen::Vector3d&,
                                              const Metric&)>& f) const override;
  const ControlSpaceParameters& parameters() const override { return params_; }
  const Eigen::AlignedBox3d& box() const override { return box_; }

 private:
  std::size_t id(int i, int j, int k) const { return (std::size_t(k) * n_ + j) * n_ + i; }
  Eigen::Vector3d node_position(std::size_t node) const;
  // Cell (lower node indices) and local coordinates of a point clamped into the box.
  void cell_of(const Eigen::Vector3d& p, int c[3], double u[3]) const;
  void reset();
  // Intersects a source into its cell's 8 nodes; returns the nodes it changed.
  void intersect_source(const MetricSource& s, std::vector<std::size_t>& changed);
  std::size_t gradation(const std::vector<std::size_t>& seeds);

  ControlSpaceParameters params_;
  Eigen::AlignedBox3d box_;
  int n_;
  Eigen::Vector3d step_;
  std::vector<Eigen::Matrix3d> t_;
};

}  // namespace acsmesh
