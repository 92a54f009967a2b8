#pragma once
// Internal algorithms on OctreeData, one file each: INT insertion, AVE build, gradation.

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

#include "acsmesh/metric_source.hpp"
#include "octree_data.hpp"

namespace acsmesh::acs {

struct SmoothResult {
  std::size_t touched = 0;  // distinct nodes popped
  std::size_t changed = 0;  // distinct nodes whose value the smoothing changed
};

// Per node: 1 when the node is one of the 27 real points of a leaf interpolated through its
// virtual subdivision. Edges between two such nodes get the stricter ratio, because derived
// points there can differ from real neighbours by twice the edge slope (docs, "gradation").
std::vector<std::uint8_t> hanging_flags(const OctreeData& d);
// Ratio applied to the edge between nodes a and b (flags from hanging_flags).
double edge_ratio(const OctreeData& d, const std::vector<std::uint8_t>& flags, std::int32_t a,
                  std::int32_t b);

// Heap-ordered (smallest size first) gradation smoothing over node edges. seeds: the nodes to
// start from; all nodes when all is true.
SmoothResult smooth_gradation(OctreeData& d, std::span<const std::int32_t> seeds, bool all);

struct InsertResult {
  std::size_t splits = 0;
};

// What INT insertion derives from a source alone: pure per source, so a batch prepares many
// in parallel ahead of the (order-dependent, sequential) insertion.
struct PreparedSource {
  Metric metric;         // clamped to [h_min, h_max]
  Eigen::Matrix3d tinv;  // metric.inverse_length_form()
  Eigen::Vector3d g;     // lattice coordinates of the position
};
PreparedSource prepare_source_int(const OctreeData& d, const MetricSource& s);

// INT insertion of one (validated) source: refine while it would change the field noticeably,
// then intersect it into the final leaf's real nodes. Changed and created nodes are appended
// to touched (possibly with repeats).
InsertResult insert_source_int(OctreeData& d, const PreparedSource& s,
                               std::vector<std::int32_t>& touched);

// INT insertion of (validated) sources in their order; returns the cells split. Sources are
// prepared in parallel chunks, inserted one by one: the same result for any thread count.
std::size_t insert_sources_int(OctreeData& d, std::span<const MetricSource> sources,
                               std::vector<std::int32_t>& touched);

// AVE build from (validated) sources on a reset structure, without the final smoothing.
std::size_t build_ave(OctreeData& d, std::span<const MetricSource> sources);

// The source's metric clamped to the parameters' [h_min, h_max].
Metric clamped_source_metric(const OctreeData& d, const MetricSource& s);

}  // namespace acsmesh::acs
