// INT insertion (paper §4.2, method 1): a source is sifted down to its leaf; the leaf is split
// while the source would change one of the leaf's nodes noticeably (δ_T(n, n ∩ s) >
// split_delta) and the leaf is long in the source's metric (side > split_length); then the
// source is intersected
// into the final leaf's real nodes. Unlike the authors' code, small-δ sources are intersected
// too, so the field at a source always satisfies it (the update API relies on it).

#include <array>
#include <cmath>

#include "acsmesh/metric_clamp.hpp"
#include "acsmesh/metric_intersection.hpp"
#include "acsmesh/metric_nonconformity.hpp"
#include "octree_algorithms.hpp"

namespace acsmesh::acs {

Metric clamped_source_metric(const OctreeData& d, const MetricSource& s) {
  return clamp_sizes(s.metric, d.params.h_min, d.params.h_max);
}

namespace {

// The real nodes of a leaf: its corners and, in a leaf next to finer ones, the real nodes at
// its child positions (they take part in interpolation at the source too).
int real_nodes(const OctreeData& d, std::int32_t leaf, std::array<std::int32_t, 27>& nodes) {
  int count = 0;
  const Cell& c = d.cells[leaf];
  if (c.sub >= 0) {
    for (std::int32_t n : d.subdiv[c.sub]) {
      if (n >= 0) nodes[count++] = n;
    }
  } else {
    for (std::int32_t n : c.corner) nodes[count++] = n;
  }
  return count;
}

// Intersections of the source with a leaf's real nodes that changes_any_node computed (in
// real_nodes order), so that the final intersection into that leaf does not repeat them.
struct NodeIntersections {
  std::array<Metric, 27> value;
  std::array<bool, 27> known{};
};

// True when intersecting the source into some real node of the leaf would change that node by
// δ_T > split_delta. Deciding on the nodes, not on the value interpolated at the source, keeps
// a fine source from being written into the far corners of a large leaf whose interpolated
// value happens to be close to it already (that over-refined whole leaves and made INT depend
// on the order of nearly equal sources).
bool changes_any_node(const OctreeData& d, std::int32_t leaf, const PreparedSource& s,
                      NodeIntersections& cut) {
  std::array<std::int32_t, 27> nodes;
  const int count = real_nodes(d, leaf, nodes);
  cut.known.fill(false);
  for (int i = 0; i < count; ++i) {
    const Eigen::Matrix3d& tn = d.t[nodes[i]];
    // ‖T_s⁻¹ T_n‖_F ≤ 1 bounds the spectral norm: the node's unit ball lies inside the
    // source's, so the intersection leaves the node as it is.
    if ((s.tinv * tn).squaredNorm() <= 1.0) continue;
    const Metric m = Metric::from_length_form(tn);
    cut.value[i] = intersect(m, s.metric);
    cut.known[i] = true;
    if (nonconformity_length_form(m, cut.value[i]) > d.params.split_delta) return true;
  }
  return false;
}

// ‖T_s⁻¹ T_n‖_F² below which metric_contains(s, n) holds for certain (its margin is
// σmax ≤ 1 − 1e-6; 2 % more absorbs the different rounding of its T_s⁻¹), so intersect()
// would return the node unchanged.
constexpr double kSurelyInside = 0.98 * (1.0 - 1e-6) * (1.0 - 1e-6);

}  // namespace

PreparedSource prepare_source_int(const OctreeData& d, const MetricSource& s) {
  // One eigendecomposition gives the clamp and, for a source within [h_min, h_max] (returned as
  // it is), T⁻¹ too, the same bits as inverse_length_form(); a clamped source is rebuilt, so its
  // T⁻¹ needs a second.
  const MetricFrame f = s.metric.frame();
  const double h_min = d.params.h_min, h_max = d.params.h_max;
  PreparedSource p{clamp_sizes(s.metric, f, h_min, h_max), {}, d.to_lattice(s.position)};
  p.tinv = sizes_within(f, h_min, h_max) ? Metric::inverse_length_form(f)
                                         : p.metric.inverse_length_form();
  return p;
}

InsertResult insert_source_int(OctreeData& d, const PreparedSource& s,
                               std::vector<std::int32_t>& touched) {
  InsertResult r;
  const Eigen::Matrix3d& tinv = s.tinv;
  std::int32_t leaf = d.locate(s.g);
  NodeIntersections cut;
  bool reuse = false;  // cut holds the final leaf's intersections
  while (d.cells[leaf].level < d.params.max_depth) {
    const double size = OctreeData::cell_size(d.cells[leaf].level);
    double side = 0.0;
    for (int k = 0; k < 3; ++k) side = std::max(side, tinv.col(k).norm() * size * d.unit(k));
    if (side <= d.params.split_length) break;
    if (!changes_any_node(d, leaf, s, cut)) {
      reuse = true;
      break;
    }
    r.splits += d.split(leaf, &touched, nullptr);
    leaf = d.locate(s.g);
  }
  std::array<std::int32_t, 27> nodes;
  const int count = real_nodes(d, leaf, nodes);
  for (int i = 0; i < count; ++i) {
    const std::int32_t n = nodes[i];
    Metric m;
    if (reuse && cut.known[i]) {
      m = cut.value[i];
    } else {
      if ((tinv * d.t[n]).squaredNorm() <= kSurelyInside) continue;
      m = intersect(Metric::from_length_form(d.t[n]), s.metric);
    }
    if ((m.length_form() - d.t[n]).norm() > 1e-15 * d.t[n].norm()) {
      d.set_node(n, m.length_form());
      touched.push_back(n);
    }
  }
  return r;
}

}  // namespace acsmesh::acs
