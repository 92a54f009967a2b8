#include "io/polygon_merge.hpp"

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>

#include "acsmesh/input_error.hpp"

namespace acsmesh::io {
namespace {

std::uint64_t edge_key(std::uint32_t from, std::uint32_t to) {
  return (std::uint64_t{from} << 32) | to;
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];  // path halving keeps chains short
      x = parent[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent[b] = a;  // the smallest triangle index is the root
  }
};

// Boundary loop of a group of triangles, or empty if it is not one simple loop through
// every boundary edge. interior marks the corners whose opposite edge was merged away.
std::vector<std::uint32_t> boundary_loop(const std::vector<std::array<std::uint32_t, 3>>& tris,
                                         const std::vector<std::uint8_t>& interior,
                                         const std::uint32_t* members, std::size_t count) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // from -> to
  edges.reserve(count + 2);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t t = members[i];
    for (int c = 0; c < 3; ++c) {
      if (interior[3 * std::size_t{t} + c]) continue;
      edges.emplace_back(tris[t][(c + 1) % 3], tris[t][(c + 2) % 3]);
    }
  }
  // A triangulated simple polygon with k triangles has k + 2 boundary edges (no inner vertex).
  if (edges.size() != count + 2) return {};
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 1; i < edges.size(); ++i) {
    if (edges[i].first == edges[i - 1].first) return {};  // a vertex twice on the boundary
  }
  const std::uint32_t start = tris[members[0]][0];
  std::vector<std::uint32_t> loop;
  loop.reserve(edges.size());
  std::uint32_t v = start;
  do {
    auto it = std::lower_bound(edges.begin(), edges.end(), std::make_pair(v, std::uint32_t{0}));
    if (it == edges.end() || it->first != v || loop.size() == edges.size()) return {};
    loop.push_back(v);
    v = it->second;
  } while (v != start);
  if (loop.size() != edges.size()) return {};  // several loops
  return loop;
}

}  // namespace

MergeStats merge_flagged_triangles(const std::vector<std::array<std::uint32_t, 3>>& tris,
                                   const std::vector<std::uint8_t>& added_corner,
                                   std::size_t max_degree, std::string_view source,
                                   PolygonSoup& soup) {
  MergeStats stats;
  const std::size_t n = tris.size();
  const bool any_flag =
      std::any_of(added_corner.begin(), added_corner.end(), [](std::uint8_t f) { return f != 0; });
  if (!any_flag) {
    for (const auto& t : tris) soup.add_face(t);
    return stats;
  }

  // Directed edge opposite each corner, sorted for lookup of its twin.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> directed(3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    for (int c = 0; c < 3; ++c) {
      directed[3 * t + c] = {edge_key(tris[t][(c + 1) % 3], tris[t][(c + 2) % 3]),
                             static_cast<std::uint32_t>(3 * t + c)};
    }
  }
  std::sort(directed.begin(), directed.end());
  auto lookup = [&](std::uint64_t key) {
    return std::equal_range(directed.begin(), directed.end(), std::make_pair(key, std::uint32_t{0}),
                            [](const auto& a, const auto& b) { return a.first < b.first; });
  };

  UnionFind groups(n);
  std::vector<std::uint8_t> interior(3 * n, 0);
  std::vector<std::uint8_t> bad(n, 0);
  for (std::size_t t = 0; t < n; ++t) {
    for (int c = 0; c < 3; ++c) {
      if (!added_corner[3 * t + c]) continue;
      const std::uint32_t a = tris[t][(c + 1) % 3];
      const std::uint32_t b = tris[t][(c + 2) % 3];
      const auto own = lookup(edge_key(a, b));
      const auto twin = lookup(edge_key(b, a));
      if (own.second - own.first != 1 || twin.second - twin.first != 1 ||
          twin.first->second / 3 == t) {
        bad[t] = 1;  // an added edge must be shared by exactly this triangle and one other
        continue;
      }
      const std::uint32_t other = twin.first->second;
      interior[3 * t + c] = 1;
      interior[other] = 1;
      groups.unite(static_cast<std::uint32_t>(t), other / 3);
    }
  }

  // Bucket triangles by group root (roots are the smallest member, so buckets list the
  // triangles in increasing order and a group is emitted at its first triangle).
  std::vector<std::uint32_t> root(n);
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t t = 0; t < n; ++t) {
    root[t] = groups.find(static_cast<std::uint32_t>(t));
    ++start[root[t] + 1];
    if (bad[t]) bad[root[t]] = 1;  // the whole group falls back
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> members(n);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < n; ++t) members[fill[root[t]]++] = static_cast<std::uint32_t>(t);

  for (std::size_t t = 0; t < n; ++t) {
    if (root[t] != t) continue;
    const std::uint32_t* group = members.data() + start[t];
    const std::size_t count = start[t + 1] - start[t];
    if (count == 1 && !bad[t]) {
      soup.add_face(tris[t]);
      continue;
    }
    std::vector<std::uint32_t> loop;
    if (!bad[t]) loop = boundary_loop(tris, interior, group, count);
    if (loop.empty()) {
      for (std::size_t i = 0; i < count; ++i) soup.add_face(tris[group[i]]);
      stats.fallback_triangles += count;
      continue;
    }
    if (loop.size() > max_degree) {
      throw InputError(InputError::Kind::kTooLarge, std::string(source),
                       "face " + std::to_string(soup.num_faces()),
                       "merged polygon has " + std::to_string(loop.size()) +
                           " corners, above the limit of " + std::to_string(max_degree));
    }
    soup.add_face(loop);
    ++stats.polygons;
  }
  return stats;
}

}  // namespace acsmesh::io
