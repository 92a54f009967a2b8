#pragma once
// ControlSpace: the adaptive control space (ACS) of paper §3 — a continuous metric field over a
// box, built from discrete MetricSources (paper §4.2) by intersection (INT) or averaging (AVE),
// smoothed to a gradation ratio β and updatable in place by new sources (docs/control-space.md).

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "acsmesh/metric.hpp"
#include "acsmesh/metric_source.hpp"

namespace acsmesh {

// How sources become a field (paper §4.2): INT sifts each source down and intersects it into
// the leaf's nodes; AVE bins sources per leaf, averages them into the nodes and extrapolates.
enum class BuildMethod : std::uint8_t { kIntersection = 1, kAverage = 2 };

// How a query blends the nodes of its cell: linear on T (the paper's choice) or log-Euclidean.
enum class InterpolationMode : std::uint8_t { kLinear = 0, kLogEuclidean = 1 };

// What gradation smoothing bounds. kSegments (default) limits the size slope on every node edge
// to ln β/√3 so that the trilinear field keeps slope ≤ ln β along every segment, not only along
// axis-parallel edges (a trilinear cell with slope s on each edge has slope √3·s on its
// diagonal). kEdges bounds node edges by β itself, as the authors' code does.
enum class GradationMode : std::uint8_t { kSegments = 0, kEdges = 1 };

struct ControlSpaceParameters {
  double h_min = 1e-4;           // smallest size any node may ask for
  double h_max = 1.0;            // the "maximum metric": isotropic h_max everywhere initially
  double beta = 2.0;             // gradation ratio (> 1)
  double split_delta = 0.2;      // split when a source changes the field by δ_T above this
  double split_length = 2.0;     // ... and the leaf side measured in the source exceeds this
  int max_depth = 15;            // levels below a root cell (<= 15: 21-bit lattice per axis)
  int root_cells = 100;          // target count of root cells, spread by the box aspect
  double box_margin = 0.01;      // the caller's box grows by this fraction of its diagonal
  double merge_distance = 1e-5;  // AVE: sources closer than this (in metric) are intersected
  GradationMode gradation = GradationMode::kSegments;

  // Throws InputError(kInvalidParameter, "control space parameters", <field>) when invalid.
  void validate() const;
};

struct ControlSpaceStats {
  std::size_t leaves = 0;
  std::size_t cells = 0;  // leaves + inner cells
  std::size_t nodes = 0;
  int max_depth = 0;      // deepest leaf below its root cell
  std::size_t bytes = 0;  // memory held by the structure (approximate, capacity based)
};

// What an update or smoothing did, so callers can see that incremental work stays local.
struct ControlSpaceUpdateReport {
  std::size_t sources = 0;         // sources inserted
  std::size_t nodes_changed = 0;   // nodes whose metric changed by insertion or smoothing
  std::size_t nodes_touched = 0;   // distinct nodes popped by gradation smoothing
  std::size_t leaves_split = 0;    // splits (including those done for 2:1 balance)
};

// One leaf as seen by visitors: its box, its depth below the root cell and its 8 corner nodes
// (index i: bit 0 = +x, bit 1 = +y, bit 2 = +z), indices valid for for_each_node.
struct ControlSpaceLeaf {
  std::int64_t id = 0;  // implementation's leaf id (OctreeControlSpace: cell index)
  Eigen::AlignedBox3d box;
  int depth = 0;
  std::array<std::int64_t, 8> corners{};
};

class ControlSpace {
 public:
  virtual ~ControlSpace() = default;

  // Metric at p; points outside the box are clamped to it.
  virtual Metric metric_at(const Eigen::Vector3d& p,
                           InterpolationMode mode = InterpolationMode::kLinear) const = 0;
  // Metric at every point of p into out (same size; std::invalid_argument otherwise).
  virtual void metric_at(std::span<const Eigen::Vector3d> p, std::span<Metric> out,
                         InterpolationMode mode = InterpolationMode::kLinear) const = 0;

  // Replaces the field by one built from sources (validated first: InputError names the
  // offending source), then gradation-smoothed.
  virtual ControlSpaceUpdateReport build(std::span<const MetricSource> sources,
                                         BuildMethod method) = 0;
  // Intersects new sources into the live field (INT rule) and, when smooth, re-smooths only the
  // nodes they changed and what that change propagates to.
  virtual ControlSpaceUpdateReport update(std::span<const MetricSource> sources,
                                          bool smooth = true) = 0;
  // Gradation smoothing of the whole field to parameters().beta.
  virtual ControlSpaceUpdateReport smooth() = 0;

  virtual ControlSpaceStats stats() const = 0;
  virtual void for_each_leaf(const std::function<void(const ControlSpaceLeaf&)>& f) const = 0;
  virtual void for_each_node(
      const std::function<void(std::int64_t, const Eigen::Vector3d&, const Metric&)>& f)
      const = 0;

  virtual const ControlSpaceParameters& parameters() const = 0;
  // The (inflated) box the field covers.
  virtual const Eigen::AlignedBox3d& box() const = 0;
};

// The caller's bounding box inflated by margin·diagonal on every side; InputError if it is
// empty, non-finite or of zero diagonal.
Eigen::AlignedBox3d control_space_box(const Eigen::AlignedBox3d& bbox, double margin);

// Checks every source against box: finite position and tensor (kNonFinite), SPD length form
// and position within one box diagonal of the box (kInvalidParameter); location "source N".
void validate_sources(std::span<const MetricSource> sources, const Eigen::AlignedBox3d& box);

// Effective per-edge ratio used by gradation smoothing for these parameters (see
// GradationMode).
double edge_gradation_ratio(const ControlSpaceParameters& p);

// ln of the ratio smoothing allows on a node edge when it grows the metric t (length form,
// t_inv = t⁻¹) of one end into the other, edge_beta being that edge's isotropic ratio
// (edge_gradation_ratio, or its square root on edges inside a virtual subdivision). kEdges:
// ln edge_beta. kSegments: ln edge_beta·√3/κ(t) (axis_gradation_factor): rotated anisotropic
// metrics need stricter axis edges for the field to stay graded along every direction.
double edge_log_ratio_from(const ControlSpaceParameters& p, double edge_beta,
                           const Eigen::Matrix3d& t, const Eigen::Matrix3d& t_inv);

}  // namespace acsmesh
