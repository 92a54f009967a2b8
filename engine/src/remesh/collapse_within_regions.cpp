// Collapses within regions: on a start mesh much finer than its sizes nearly every edge is
// short, and the sweep's collapses are its serial part (bunny_loop2: 540 k collapses, and the
// choices that a collapse before made stale, in turn). Here the mesh's vertices are cut into
// regions of consecutive Z-order cells, and each region takes its own short edges, shortest
// first, while the other regions do the same.
//
// Why regions cannot meet: a vertex is deep when it and all its neighbours belong to its region,
// and a collapse is made only when both ends and all their neighbours are deep. What it reads
// and writes is then incident to deep vertices of one region, whose elements have all their
// vertices in that region. A collapse links only vertices of its region, so a deep vertex stays
// deep and a border vertex's ring never changes: the deep flags hold through the sweep.
//
// Each region's order is fixed (length as a float, then edge index) and the regions share
// nothing, so the result does not depend on the thread count. The edges left out (across
// borders, beside them, or refused) go to the usual sweep after.

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "mesh/morton_code.hpp"
#include "remesh/collapse_queue.hpp"
#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {
namespace {

// Z-order cells of the bounding box's 32 x 32 x 32 grid (the codes' top 15 bits).
constexpr int kCellBits = 15;
constexpr std::size_t kCells = std::size_t{1} << kCellBits;

struct Regions {
  std::vector<std::uint16_t> of_vertex;  // region of each vertex
  std::vector<std::uint8_t> deep;        // the vertex and its neighbours in its region
  std::vector<std::uint32_t> start;      // region k's vertices: vertices[start[k], start[k+1])
  std::vector<int> vertices;
  std::size_t count() const { return start.size() - 1; }
};

// Consecutive cells along the Z-order curve, each region closed once it holds `per_region`
// vertices: compact pieces of surface, of about equal size.
Regions cut_into_regions(const RemeshState& s, std::size_t per_region) {
  const TriMesh& m = s.mesh;
  Eigen::AlignedBox3d box;
  for (auto v : m.vertices()) box.extend(s.pos(v));
  const MortonCode morton(box);
  Regions r;
  r.of_vertex.resize(m.n_vertices());
  std::vector<std::uint32_t> cell_vertices(kCells, 0);
  for (auto v : m.vertices()) {
    const auto cell = static_cast<std::uint16_t>(morton(s.pos(v)) >> (63 - kCellBits));
    r.of_vertex[v.idx()] = cell;
    ++cell_vertices[cell];
  }
  std::vector<std::uint16_t> cell_region(kCells);
  r.start = {0};
  std::uint32_t in_region = 0;
  for (std::size_t c = 0; c < kCells; ++c) {
    if (in_region >= per_region) {
      r.start.push_back(r.start.back() + in_region);
      in_region = 0;
    }
    cell_region[c] = static_cast<std::uint16_t>(r.start.size() - 1);
    in_region += cell_vertices[c];
  }
  if (in_region > 0) r.start.push_back(r.start.back() + in_region);
  r.vertices.resize(r.start.back());
  std::vector<std::uint32_t> fill(r.start.begin(), r.start.end() - 1);
  for (auto v : m.vertices()) {
    const std::uint16_t region = cell_region[r.of_vertex[v.idx()]];
    r.of_vertex[v.idx()] = region;
    r.vertices[fill[region]++] = v.idx();
  }
  r.deep.assign(m.n_vertices(), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(m.n_vertices()), 4096),
                    [&](const tbb::blocked_range<int>& range) {
                      for (int i = range.begin(); i != range.end(); ++i) {
                        const OpenMesh::VertexHandle v(i);
                        if (m.status(v).deleted()) continue;
                        bool deep = true;
                        for (auto w : m.vv_range(v)) deep &= r.of_vertex[w.idx()] == r.of_vertex[i];
                        r.deep[i] = deep ? 1 : 0;
                      }
                    });
  return r;
}

// Whether both ends of e and all their neighbours are deep: all a collapse of e reads or
// writes then lies inside one region.
bool inside_one_region(const TriMesh& m, const Regions& r, OpenMesh::EdgeHandle e) {
  for (int side = 0; side < 2; ++side) {
    const auto v = m.to_vertex_handle(m.halfedge_handle(e, side));
    if (!r.deep[v.idx()]) return false;
    for (auto w : m.vv_range(v)) {
      if (!r.deep[w.idx()]) return false;
    }
  }
  return true;
}

// Region k's short edges inside it, shortest first (length as a float, then index), into
// `queue`. Reads only region k's vertices and their rings, which no other region writes.
void queue_region(const RemeshState& s, const Regions& r, std::size_t k,
                  std::vector<QueuedEdge>& queue) {
  const TriMesh& m = s.mesh;
  queue.clear();
  for (std::uint32_t i = r.start[k]; i < r.start[k + 1]; ++i) {
    const OpenMesh::VertexHandle v(r.vertices[i]);
    if (!r.deep[v.idx()]) continue;
    for (auto h : m.voh_range(v)) {
      if (m.to_vertex_handle(h).idx() < v.idx()) continue;  // each edge from its lower end
      const auto e = m.edge_handle(h);
      const double l = s.edge_length(e);
      if (l < collapse_threshold(s, e) && inside_one_region(m, r, e)) {
        queue.push_back({static_cast<float>(l), e.idx()});
      }
    }
  }
  std::sort(queue.begin(), queue.end());
}

// An eighth of the live vertices a region, within [kSmallestRegion, cap]: meshes too small for
// regions of the cap still get eight (bunny, 35 k vertices: collapses 0.114-0.121 ->
// 0.086-0.091 s). Smaller regions leave more edges beside their borders to the sweep, and the
// outputs move more: bunny cut into regions of 1 024 ended over its tolerance (decision 0008),
// so the floor only applies under 8 k vertices.
constexpr std::size_t kSmallestRegion = 1024;

std::size_t region_vertices(std::size_t live, std::size_t cap) {
  return std::min(cap, std::max(live / 8, kSmallestRegion));
}

}  // namespace

std::size_t collapse_within_regions(RemeshState& s) {
  TriMesh& m = s.mesh;
  std::size_t live = 0;
  for ([[maybe_unused]] auto v : m.vertices()) ++live;  // the range skips deleted vertices
  const std::size_t per_region = region_vertices(live, s.collapse_region_vertices);
  if (per_region == 0 || live < 4 * per_region) return 0;
  const Regions regions = cut_into_regions(s, per_region);
  if (regions.count() < 4) return 0;

  // One tick for the whole sweep: every stamp it gives is later than every failure recorded
  // before, which is all the stamps promise (change_stamps.hpp).
  s.stamps.tick();
  tbb::enumerable_thread_specific<std::vector<QueuedEdge>> queues;
  tbb::combinable<std::size_t> collapses([] { return std::size_t{0}; });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, regions.count(), 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<QueuedEdge>& queue = queues.local();
                      std::size_t& done = collapses.local();
                      for (std::size_t k = range.begin(); k != range.end(); ++k) {
                        queue_region(s, regions, k, queue);
                        for (const QueuedEdge& entry : queue) {
                          const OpenMesh::EdgeHandle e(entry.edge);
                          // Still inside: a collapse moves v0's edges to v1, whose ring is then the
                          // deep vertices around v0 and v1, and a ring only ever gains such a v1.
                          if (m.status(e).deleted()) continue;
                          const auto h = choose_collapse(s, e, collapse_threshold(s, e));
                          if (!h.is_valid()) continue;
                          collapse_edge_in_place(s, h);
                          ++done;
                        }
                      }
                    });
  const std::size_t total = collapses.combine([](std::size_t a, std::size_t b) { return a + b; });
  if (total > 0) s.deleted_since_compact = true;
  s.stamps.tick();
  return total;
}

}  // namespace acsmesh::remesh_ops
