// Undirected edge table by a counting sort on the smaller end vertex, then a small sort of
// each bucket by the larger one: O(corners), deterministic, and no hash map.

#include <algorithm>

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {

EdgeTable build_edge_table(FlatMesh& mesh) {
  const std::size_t nc = mesh.corners.size();
  const std::size_t nv = mesh.points.size();
  mesh.corner_face.resize(nc);
  mesh.next_corner.resize(nc);
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    for (std::uint32_t c = b; c < e; ++c) {
      mesh.corner_face[c] = f;
      mesh.next_corner[c] = c + 1;
    }
    mesh.next_corner[e - 1] = b;
  }

  // Bucket the halfedges by min(end vertices).
  std::vector<std::uint32_t> bucket_start(nv + 1, 0);
  std::vector<std::uint32_t> other(nc);  // larger end vertex of corner c's edge
  for (std::uint32_t c = 0; c < nc; ++c) {
    const std::uint32_t a = mesh.corners[c], b = mesh.corners[mesh.next(c)];
    other[c] = std::max(a, b);
    ++bucket_start[std::min(a, b) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<std::uint32_t> fill(bucket_start.begin(), bucket_start.end() - 1);
  std::vector<std::uint32_t> order(nc);
  for (std::uint32_t c = 0; c < nc; ++c) {
    order[fill[std::min(mesh.corners[c], mesh.corners[mesh.next(c)])]++] = c;
  }

  EdgeTable table;
  table.corner_edge.resize(nc);

  table.edge_start.reserve(nc / 2 + 2);
  const auto by_other = [&](std::uint32_t x, std::uint32_t y) {
    return other[x] != other[y] ? other[x] < other[y] : x < y;
  };
  std::uint32_t out = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const auto b = order.begin() + bucket_start[v], e = order.begin() + bucket_start[v + 1];
    if (e - b < 16) {
      for (auto i = b + 1; i < e; ++i) {  // insertion sort: buckets are tiny
        const std::uint32_t x = *i;
        auto j = i;
        for (; j > b && by_other(x, *(j - 1)); --j) *j = *(j - 1);
        *j = x;
      }
    } else {
      std::sort(b, e, by_other);
    }
    for (auto i = b; i < e; ++i) {
      if (i != b && other[*i] != other[*(i - 1)]) table.edge_start.push_back(out);
      if (i == b && out != 0) table.edge_start.push_back(out);
      table.corner_edge[*i] = static_cast<std::uint32_t>(table.edge_start.size() - 1);
      ++out;
    }
  }
  if (out > 0) table.edge_start.push_back(out);
  table.edge_corners = std::move(order);  // the sorted buckets are the edges' corner lists
  return table;
}

}  // namespace acsmesh::prep
