#pragma once
// Upper bounds on the input distance of each edge's guard points (its midpoint and quarter
// points), kept through the smoothing steps of one pass. The distance from a set is
// 1-Lipschitz: when a smoothing move shifts a guard point by δ, it lies within its old bound
// + δ of the input, and while that is within the Hausdorff tolerance the guard's walk for it
// can be skipped (tangential_smoothing.cpp). A bound holds while neither end of its edge has
// changed since it was written (change_stamps.hpp).

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "remesh/change_stamps.hpp"
#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

class ChordBoundCache {
 public:
  using Bounds = std::array<double, 3>;  // by kChordGuardFractions, from the end named

  // Starts an empty cache for the mesh as it is (no edges are added while it is in use), unless
  // most of its edges are deleted ones awaiting compaction: the entries are by edge index (a
  // mesh of 54 k edges among 1.67 M would take 33 MB). The loop compacts before it smooths, so
  // there the cache is always kept. Without a cache every guard point is walked.
  void begin(const TriMesh& m) {
    std::size_t live = 0;
    for (auto e : m.edges()) live += m.status(e).deleted() ? 0 : 1;
    if (2 * live >= m.n_edges()) entries_.assign(m.n_edges(), Entry{});
  }
  // Frees the entries.
  void end() { std::vector<Entry>().swap(entries_); }
  bool active() const { return !entries_.empty(); }

  // The bounds of e's guard points from `from`'s end, when they hold: false when none were
  // written or an end changed since.
  bool lookup(const TriMesh& m, const ChangeStamps& stamps, OpenMesh::EdgeHandle e,
              OpenMesh::VertexHandle from, Bounds& out) const {
    const Entry& x = entries_[e.idx()];
    if (x.written.clock == 0) return false;
    const auto h = m.halfedge_handle(e, 0);
    if (!stamps.vertex_unchanged_since(m.from_vertex_handle(h), x.written) ||
        !stamps.vertex_unchanged_since(m.to_vertex_handle(h), x.written)) {
      return false;
    }
    const bool forward = m.from_vertex_handle(h) == from;
    for (int i = 0; i < 3; ++i) out[i] = x.bound[forward ? i : 2 - i];
    return true;
  }

  // Records bounds of e's guard points from `from`'s end, valid from `now` on.
  void store(const TriMesh& m, OpenMesh::EdgeHandle e, OpenMesh::VertexHandle from, const Bounds& b,
             ChangeStamps::Moment now) {
    Entry& x = entries_[e.idx()];
    const bool forward = m.from_vertex_handle(m.halfedge_handle(e, 0)) == from;
    for (int i = 0; i < 3; ++i) x.bound[forward ? i : 2 - i] = rounded_up(b[i]);
    x.written = now;
  }

 private:
  // Floats keep an entry at 20 bytes; a bound must not shrink on the way.
  static float rounded_up(double d) {
    float f = static_cast<float>(d);
    if (static_cast<double>(f) < d) f = std::nextafter(f, INFINITY);
    return f;
  }
  struct Entry {
    std::array<float, 3> bound{};
    ChangeStamps::Moment written{0, 0};  // clock 0: nothing written
  };
  std::vector<Entry> entries_;
};

}  // namespace acsmesh::remesh_ops
