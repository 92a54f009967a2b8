#pragma once
// Change stamps of the remeshing loop: when each vertex last changed (moved, got new vertex
// data, or had its one-ring or incident edges edited), on a clock that ticks before every
// change. An operator whose test on a vertex or edge fails records the clock on it; while
// nothing that test reads carries a later stamp, the test would fail again exactly the same
// way, so the operator skips it. The output is bit-identical to re-running every test; only
// the settled parts of the mesh stop costing time in later sweeps.

#include <cstdint>
#include <limits>

#include "acsmesh/mesh_types.hpp"
#include "mesh/growth_room.hpp"

namespace acsmesh::remesh_ops {

class ChangeStamps {
 public:
  // Stamps are mesh properties so that they follow the handles through garbage collection.
  // The clock restarts after last_clock (tests pass a small one to reach the restart).
  explicit ChangeStamps(TriMesh& mesh,
                        std::uint32_t last_clock = std::numeric_limits<std::uint32_t>::max())
      : mesh_(mesh), last_clock_(last_clock) {
    mesh_.add_property(changed_);
    give_new_property_room(mesh_, changed_);
  }
  ChangeStamps(const ChangeStamps&) = delete;
  ChangeStamps& operator=(const ChangeStamps&) = delete;

  void remove_properties() {
    mesh_.remove_property(changed_);
    if (recording_failures()) {
      mesh_.remove_property(vertex_failed_);
      mesh_.remove_property(edge_failed_);
    }
  }

  // Adds the failure records (none recorded yet), once; sweeps that record failures call it
  // first, not in parallel. Only the flips and the smoothing record failures, and they first
  // run on the compacted mesh: a record per start-mesh element was 9 MB on bunny_loop2, through
  // the remesh's memory peak.
  void record_failures() {
    if (recording_failures()) return;
    mesh_.add_property(vertex_failed_);
    mesh_.add_property(edge_failed_);
    give_new_property_room(mesh_, vertex_failed_);
    give_new_property_room(mesh_, edge_failed_);
  }
  bool recording_failures() const { return vertex_failed_.is_valid(); }

  // Starts a new change: every stamp given until the next tick is later than every failure
  // recorded before this call. Not thread-safe; parallel sweeps tick once before each batch
  // whose members do not read each other's state.
  void tick() {
    // At the end of the range every recorded failure is forgotten (the tests just run again).
    if (clock_ >= last_clock_) restart();
    ++clock_;
  }
  void changed(OpenMesh::VertexHandle v) { mesh_.property(changed_, v) = clock_; }
  void changed_with_ring(OpenMesh::VertexHandle v) {
    changed(v);
    for (auto w : mesh_.vv_range(v)) changed(w);
  }

  // The clock now, for a later edge_unchanged_since: a test computed ahead of its use is still
  // right while nothing it reads changed after this moment.
  struct Moment {
    std::uint32_t clock;
    std::uint32_t restarts;
  };
  Moment now() const { return {clock_, restarts_}; }
  // True when neither end of e nor an opposite vertex of its triangles changed after `then`
  // (false across a restart, which forgets every stamp): the vertices edge_settled reads.
  bool edge_unchanged_since(OpenMesh::EdgeHandle e, Moment then) const {
    return then.restarts == restarts_ && !edge_changed_after(e, then.clock);
  }

  // True when v did not change after `then` (false across a restart).
  bool vertex_unchanged_since(OpenMesh::VertexHandle v, Moment then) const {
    return then.restarts == restarts_ && stamp(v) <= then.clock;
  }

  // A failed test of v that reads only v and its neighbours (after record_failures()).
  void vertex_failed(OpenMesh::VertexHandle v) { mesh_.property(vertex_failed_, v) = clock_; }
  void vertex_retry(OpenMesh::VertexHandle v) { mesh_.property(vertex_failed_, v) = kNever; }
  bool vertex_settled(OpenMesh::VertexHandle v) const {
    if (!recording_failures()) return false;
    const std::uint32_t failed = mesh_.property(vertex_failed_, v);
    if (failed == kNever || stamp(v) > failed) return false;
    for (auto w : mesh_.vv_range(v)) {
      if (stamp(w) > failed) return false;
    }
    return true;
  }

  // A failed test of e that reads only its ends and the opposite vertices of its triangles
  // (after record_failures()).
  void edge_failed(OpenMesh::EdgeHandle e) { mesh_.property(edge_failed_, e) = clock_; }
  void edge_retry(OpenMesh::EdgeHandle e) { mesh_.property(edge_failed_, e) = kNever; }
  bool edge_settled(OpenMesh::EdgeHandle e) const {
    if (!recording_failures()) return false;
    const std::uint32_t failed = mesh_.property(edge_failed_, e);
    return failed != kNever && !edge_changed_after(e, failed);
  }

 private:
  static constexpr std::uint32_t kNever = 0;  // no failure recorded: test it
  void restart() {
    for (auto v : mesh_.vertices()) mesh_.property(changed_, v) = 0;
    if (recording_failures()) {
      for (auto v : mesh_.vertices()) mesh_.property(vertex_failed_, v) = kNever;
      for (auto e : mesh_.edges()) mesh_.property(edge_failed_, e) = kNever;
    }
    clock_ = 1;
    ++restarts_;
  }
  std::uint32_t stamp(OpenMesh::VertexHandle v) const { return mesh_.property(changed_, v); }
  // Whether an end of e or an opposite vertex of its triangles carries a stamp after `clock`.
  bool edge_changed_after(OpenMesh::EdgeHandle e, std::uint32_t clock) const {
    for (int side = 0; side < 2; ++side) {
      const auto h = mesh_.halfedge_handle(e, side);
      if (stamp(mesh_.to_vertex_handle(h)) > clock) return true;
      if (!mesh_.is_boundary(h) &&
          stamp(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h))) > clock) {
        return true;
      }
    }
    return false;
  }

  TriMesh& mesh_;
  std::uint32_t last_clock_;
  // 32 bits are plenty for a tick per split, collapse, flip or smoothing colour and keep the
  // stamps at 4 bytes each (bunny_loop2's start mesh has 1.6 M edges; 64 bits added 41 MB).
  std::uint32_t clock_ = 1;  // above kNever, so a failure is always recorded as one
  std::uint32_t restarts_ = 0;
  OpenMesh::VPropHandleT<std::uint32_t> changed_;
  OpenMesh::VPropHandleT<std::uint32_t> vertex_failed_;
  OpenMesh::EPropHandleT<std::uint32_t> edge_failed_;
};

}  // namespace acsmesh::remesh_ops
