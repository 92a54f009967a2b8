#include "mesh/stable_compaction.hpp"

#include <bit>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace acsmesh {

namespace {

// The rank of each live element among the live ones: its index once the others are removed.
class LiveRank {
 public:
  template <typename IsLive>
  LiveRank(std::size_t n, IsLive&& is_live) : words_((n + 63) / 64, 0), before_(words_.size()) {
    for (std::size_t i = 0; i < n; ++i) {
      if (is_live(i)) words_[i / 64] |= std::uint64_t{1} << (i % 64);
    }
    std::uint32_t count = 0;
    for (std::size_t w = 0; w < words_.size(); ++w) {
      before_[w] = count;
      count += static_cast<std::uint32_t>(std::popcount(words_[w]));
    }
    live_ = count;
  }
  bool live(std::size_t i) const { return (words_[i / 64] >> (i % 64)) & 1; }
  int operator()(std::size_t i) const {
    const std::uint64_t below = words_[i / 64] & ((std::uint64_t{1} << (i % 64)) - 1);
    return static_cast<int>(before_[i / 64] + static_cast<std::uint32_t>(std::popcount(below)));
  }
  std::size_t live_count() const { return live_; }

 private:
  std::vector<std::uint64_t> words_;
  std::vector<std::uint32_t> before_;  // live elements in the words before
  std::size_t live_ = 0;
};

// Copies element `from`'s value of every property in [begin, end) to element `to`.
template <typename PropIterator>
void copy_properties(PropIterator begin, PropIterator end, std::size_t from, std::size_t to) {
  for (auto it = begin; it != end; ++it) {
    if (*it != nullptr) (*it)->copy(from, to);
  }
}

// Calls move(i, rank(i)) for each survivor i whose index changes, in increasing i: each moves
// down (never up), so no survivor is overwritten before it has moved.
template <typename Move>
void move_survivors(const LiveRank& rank, std::size_t n, Move&& move) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!rank.live(i)) continue;
    const auto to = static_cast<std::size_t>(rank(i));
    if (to != i) move(i, to);
  }
}

}  // namespace

void compact_stably(TriMesh& m) {
  if (!m.has_vertex_status() || !m.has_edge_status() || !m.has_face_status()) {
    throw std::logic_error("compact_stably: the mesh needs vertex, edge and face status");
  }
  const LiveRank vertex_rank(m.n_vertices(), [&](std::size_t i) {
    return !m.status(OpenMesh::VertexHandle(static_cast<int>(i))).deleted();
  });
  const LiveRank edge_rank(m.n_edges(), [&](std::size_t i) {
    return !m.status(OpenMesh::EdgeHandle(static_cast<int>(i))).deleted();
  });
  const LiveRank face_rank(m.n_faces(), [&](std::size_t i) {
    return !m.status(OpenMesh::FaceHandle(static_cast<int>(i))).deleted();
  });

  // Each survivor moves to its rank with its properties.
  move_survivors(vertex_rank, m.n_vertices(), [&](std::size_t i, std::size_t to) {
    m.vertex(OpenMesh::VertexHandle(static_cast<int>(to))) =
        m.vertex(OpenMesh::VertexHandle(static_cast<int>(i)));
    copy_properties(m.vprops_begin(), m.vprops_end(), i, to);
  });
  move_survivors(edge_rank, m.n_edges(), [&](std::size_t i, std::size_t to) {
    m.edge(OpenMesh::EdgeHandle(static_cast<int>(to))) =
        m.edge(OpenMesh::EdgeHandle(static_cast<int>(i)));
    copy_properties(m.eprops_begin(), m.eprops_end(), i, to);
    for (std::size_t side = 0; side < 2; ++side) {
      copy_properties(m.hprops_begin(), m.hprops_end(), 2 * i + side, 2 * to + side);
    }
  });
  move_survivors(face_rank, m.n_faces(), [&](std::size_t i, std::size_t to) {
    m.face(OpenMesh::FaceHandle(static_cast<int>(to))) =
        m.face(OpenMesh::FaceHandle(static_cast<int>(i)));
    copy_properties(m.fprops_begin(), m.fprops_end(), i, to);
  });
  m.resize(vertex_rank.live_count(), edge_rank.live_count(), face_rank.live_count());

  // The moved elements still name their neighbours by old index; each reads only its own
  // fields (set_next_halfedge_handle also writes the next's prev, which nothing reads here).
  const auto new_halfedge = [&](OpenMesh::HalfedgeHandle h) {
    const std::size_t i = static_cast<std::size_t>(h.idx());
    return OpenMesh::HalfedgeHandle(2 * edge_rank(i / 2) + static_cast<int>(i % 2));
  };
  for (auto v : m.vertices()) {
    const auto h = m.halfedge_handle(v);
    if (h.is_valid()) m.set_halfedge_handle(v, new_halfedge(h));
  }
  for (auto h : m.halfedges()) {
    m.set_vertex_handle(h, OpenMesh::VertexHandle(
                               vertex_rank(static_cast<std::size_t>(m.to_vertex_handle(h).idx()))));
    m.set_next_halfedge_handle(h, new_halfedge(m.next_halfedge_handle(h)));
    const auto f = m.face_handle(h);
    if (f.is_valid()) {
      m.set_face_handle(h, OpenMesh::FaceHandle(face_rank(static_cast<std::size_t>(f.idx()))));
    }
  }
  for (auto f : m.faces()) m.set_halfedge_handle(f, new_halfedge(m.halfedge_handle(f)));
}

}  // namespace acsmesh
