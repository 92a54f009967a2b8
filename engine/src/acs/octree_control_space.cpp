// OctreeControlSpace: construction, build / update / smooth entry points, statistics and
// visitors. The algorithms themselves live in octree_*.cpp and gradation_smoothing.cpp.

#include "acsmesh/octree_control_space.hpp"

#include <algorithm>

#include "octree_algorithms.hpp"
#include "octree_data.hpp"

namespace acsmesh {

OctreeControlSpace::OctreeControlSpace(const Eigen::AlignedBox3d& bbox,
                                       const ControlSpaceParameters& params)
    : d_(std::make_unique<acs::OctreeData>()) {
  params.validate();
  d_->init(control_space_box(bbox, params.box_margin), params);
}

OctreeControlSpace::OctreeControlSpace(std::unique_ptr<acs::OctreeData> data)
    : d_(std::move(data)) {}

OctreeControlSpace::~OctreeControlSpace() = default;
OctreeControlSpace::OctreeControlSpace(OctreeControlSpace&&) noexcept = default;
OctreeControlSpace& OctreeControlSpace::operator=(OctreeControlSpace&&) noexcept = default;

OctreeControlSpace OctreeControlSpace::clone() const {
  auto copy = std::make_unique<acs::OctreeData>(*d_);
  // A copied vector holds exactly its size; give the copy the original's spare capacity so
  // that its first update grows like the original's would, not by reallocating every array.
  const acs::OctreeData& o = *d_;
  copy->cells.reserve(o.cells.capacity());
  copy->child.reserve(o.child.capacity());
  copy->subdiv.reserve(o.subdiv.capacity());
  copy->t.reserve(o.t.capacity());
  copy->key.reserve(o.key.capacity());
  copy->hmin.reserve(o.hmin.capacity());
  copy->hmax.reserve(o.hmax.capacity());
  return OctreeControlSpace(std::move(copy));
}

ControlSpaceUpdateReport OctreeControlSpace::build(std::span<const MetricSource> sources,
                                                   BuildMethod method) {
  validate_sources(sources, d_->box);
  ControlSpaceUpdateReport r;
  r.sources = sources.size();
  if (method == BuildMethod::kAverage) {
    r.leaves_split = acs::build_ave(*d_, sources);
  } else {
    d_->reset();
    std::vector<std::int32_t> touched;
    r.leaves_split = acs::insert_sources_int(*d_, sources, touched);
  }
  const acs::SmoothResult sm = acs::smooth_gradation(*d_, {}, true);
  r.nodes_touched = sm.touched;
  r.nodes_changed = sm.changed;
  return r;
}

void OctreeControlSpace::insert_unsmoothed(std::span<const MetricSource> sources) {
  validate_sources(sources, d_->box);
  std::vector<std::int32_t> touched;
  acs::insert_sources_int(*d_, sources, touched);
}

void OctreeControlSpace::set_cell_limit(std::size_t max_cells) {
  d_->max_cells = max_cells;
}

ControlSpaceUpdateReport OctreeControlSpace::update(std::span<const MetricSource> sources,
                                                    bool smooth) {
  validate_sources(sources, d_->box);  // all first: a bad batch leaves the field unchanged
  ControlSpaceUpdateReport r;
  r.sources = sources.size();
  std::vector<std::int32_t> touched;
  r.leaves_split = acs::insert_sources_int(*d_, sources, touched);
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  r.nodes_changed = touched.size();
  if (smooth) {
    const acs::SmoothResult sm = acs::smooth_gradation(*d_, touched, false);
    r.nodes_touched = sm.touched;
    r.nodes_changed += sm.changed;
  }
  return r;
}

ControlSpaceUpdateReport OctreeControlSpace::smooth() {
  const acs::SmoothResult sm = acs::smooth_gradation(*d_, {}, true);
  ControlSpaceUpdateReport r;
  r.nodes_touched = sm.touched;
  r.nodes_changed = sm.changed;
  return r;
}

ControlSpaceStats OctreeControlSpace::stats() const {
  ControlSpaceStats s;
  s.cells = d_->cells.size();
  for (const acs::Cell& c : d_->cells) {
    if (c.first_child < 0) {
      ++s.leaves;
      s.max_depth = std::max(s.max_depth, static_cast<int>(c.level));
    }
  }
  s.nodes = d_->t.size();
  s.bytes = d_->bytes();
  return s;
}

void OctreeControlSpace::for_each_leaf(
    const std::function<void(const ControlSpaceLeaf&)>& f) const {
  const acs::OctreeData& d = *d_;
  for (std::size_t id = 0; id < d.cells.size(); ++id) {
    const acs::Cell& c = d.cells[id];
    if (c.first_child >= 0) continue;
    const std::uint32_t s = acs::OctreeData::cell_size(c.level);
    ControlSpaceLeaf leaf;
    leaf.id = static_cast<std::int64_t>(id);
    leaf.box = Eigen::AlignedBox3d(
        d.position(acs::pack_key(c.origin[0], c.origin[1], c.origin[2])),
        d.position(acs::pack_key(c.origin[0] + s, c.origin[1] + s, c.origin[2] + s)));
    leaf.depth = c.level;
    for (int i = 0; i < 8; ++i) leaf.corners[i] = c.corner[i];
    f(leaf);
  }
}

void OctreeControlSpace::for_each_node(
    const std::function<void(std::int64_t, const Eigen::Vector3d&, const Metric&)>& f) const {
  for (std::size_t i = 0; i < d_->t.size(); ++i) {
    const auto n = static_cast<std::int32_t>(i);
    f(n, d_->position(n), Metric::from_length_form(d_->t[n]));
  }
}

const ControlSpaceParameters& OctreeControlSpace::parameters() const {
  return d_->params;
}
const Eigen::AlignedBox3d& OctreeControlSpace::box() const {
  return d_->box;
}
std::array<int, 3> OctreeControlSpace::root_grid() const {
  return d_->roots;
}

std::vector<OctreeControlSpace::NodeEdge> OctreeControlSpace::node_edges() const {
  const acs::OctreeData& d = *d_;
  std::vector<std::array<std::int64_t, 2>> e;
  auto add = [&](std::int64_t a, std::int64_t b) { e.push_back({std::min(a, b), std::max(a, b)}); };
  for (const acs::Cell& c : d.cells) {
    if (c.first_child >= 0) continue;
    for (int i = 0; i < 8; ++i) {
      for (int k = 0; k < 3; ++k) {
        if ((i >> k) & 1) continue;
        const int j = i | (1 << k);
        std::int32_t m = -1;
        if (c.sub >= 0) {
          int a[3];
          for (int q = 0; q < 3; ++q) a[q] = ((i >> q) & 1) * 2;
          a[k] = 1;
          m = d.subdiv[c.sub][a[0] + 3 * a[1] + 9 * a[2]];
        }
        if (m >= 0) {
          add(c.corner[i], m);
          add(m, c.corner[j]);
        } else {
          add(c.corner[i], c.corner[j]);
        }
      }
    }
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  const std::vector<std::uint8_t> flags = acs::hanging_flags(d);
  std::vector<NodeEdge> out;
  out.reserve(e.size());
  for (const auto& p : e) {
    out.push_back({p[0], p[1],
                   acs::edge_ratio(d, flags, static_cast<std::int32_t>(p[0]),
                                   static_cast<std::int32_t>(p[1]))});
  }
  return out;
}

bool OctreeControlSpace::is_balanced() const {
  return d_->balanced();
}

}  // namespace acsmesh
