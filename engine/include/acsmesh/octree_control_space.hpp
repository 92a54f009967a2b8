#pragma once
// OctreeControlSpace: the primary ControlSpace — a near-cubic grid of root cells, each an octree
// of up to 15 levels kept 2:1 balanced across faces, edges and corners; metrics (length form T)
// live at lattice nodes shared by the leaves; queries interpolate trilinearly, continuously
// across hanging nodes (docs/control-space.md).

#include <memory>
#include <vector>

#include "acsmesh/control_space.hpp"

namespace acsmesh {

namespace acs {
struct OctreeData;
}

class OctreeControlSpace final : public ControlSpace {
 public:
  // An unrefined control space over control_space_box(bbox, params.box_margin) holding the
  // maximum metric (isotropic h_max). Throws InputError for invalid parameters or box.
  OctreeControlSpace(const Eigen::AlignedBox3d& bbox, const ControlSpaceParameters& params);
  // Takes over already validated data (used by the loader).
  explicit OctreeControlSpace(std::unique_ptr<acs::OctreeData> data);
  ~OctreeControlSpace() override;
  OctreeControlSpace(OctreeControlSpace&&) noexcept;
  OctreeControlSpace& operator=(OctreeControlSpace&&) noexcept;
  // Deep copy (the incremental-update tests compare a copy against a rebuild).
  OctreeControlSpace clone() const;

  Metric metric_at(const Eigen::Vector3d& p,
                   InterpolationMode mode = InterpolationMode::kLinear) const override;
  void metric_at(std::span<const Eigen::Vector3d> p, std::span<Metric> out,
                 InterpolationMode mode = InterpolationMode::kLinear) const override;
  // Length form at p (linear interpolation), without building a Metric.
  Eigen::Matrix3d length_form_at(const Eigen::Vector3d& p) const;
  // Id of the leaf a query at p uses.
  std::int64_t leaf_at(const Eigen::Vector3d& p) const;
  // Length form at p (clamped into the leaf) as the given leaf interpolates it; two leaves
  // sharing a face agree on it (continuity checks).
  Eigen::Matrix3d length_form_in_leaf(std::int64_t leaf, const Eigen::Vector3d& p) const;

  ControlSpaceUpdateReport build(std::span<const MetricSource> sources,
                                 BuildMethod method) override;
  ControlSpaceUpdateReport update(std::span<const MetricSource> sources,
                                  bool smooth = true) override;
  ControlSpaceUpdateReport smooth() override;
  // INT insertion without smoothing or change tracking: a build fed piece by piece. Sources
  // inserted in build's order into a new space, then smooth(), give build()'s field bit for
  // bit. Each piece is validated first.
  void insert_unsmoothed(std::span<const MetricSource> sources);

  ControlSpaceStats stats() const override;
  void for_each_leaf(const std::function<void(const ControlSpaceLeaf&)>& f) const override;
  void for_each_node(const std::function<void(std::int64_t, const Eigen::Vector3d&, const Metric&)>&
                         f) const override;

  const ControlSpaceParameters& parameters() const override;
  const Eigen::AlignedBox3d& box() const override;
  // Root cells per axis (each in [1, 32]).
  std::array<int, 3> root_grid() const;

  // Two nodes joined by a leaf edge and the ratio gradation smoothing bounds it to.
  struct NodeEdge {
    std::int64_t a, b;
    double beta;
  };
  // Every pair of nodes joined by a leaf edge (a coarse edge with a real midpoint counts as its
  // two halves): the edges gradation smoothing bounds.
  std::vector<NodeEdge> node_edges() const;
  // True when every leaf differs by at most one level from every leaf it touches.
  bool is_balanced() const;

  // Caps the cells later updates may create (0 = none): past it, update() throws
  // InputError(kTooLarge) and leaves a valid but partly refined field (callers discard it).
  void set_cell_limit(std::size_t max_cells);

  // Internal data, for the engine's serializer only.
  const acs::OctreeData& data() const { return *d_; }

 private:
  std::unique_ptr<acs::OctreeData> d_;
};

}  // namespace acsmesh
