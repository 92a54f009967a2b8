#include "acsmesh/triangle_bvh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "mesh/median_split_tree.hpp"

namespace acsmesh {
namespace {

// Ranges at least this long build their two subtrees in parallel.
constexpr std::uint32_t kParallelRange = 1u << 14;

// Closest point on segment [a, b] with its parameter; a zero-length segment gives a.
double closest_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, double& t) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

// Zero-area (or nearly collinear) triangles: the nearest of the three edges. The barycentric
// regions below divide by |ab × ac|², which vanishes here.
SurfacePoint closest_on_degenerate(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  double t0, t1, t2;
  const double d0 = closest_on_segment(p, a, b, t0);
  const double d1 = closest_on_segment(p, b, c, t1);
  const double d2 = closest_on_segment(p, c, a, t2);
  SurfacePoint s;
  if (d0 <= d1 && d0 <= d2) {
    s.barycentric = {1 - t0, t0, 0};
  } else if (d1 <= d2) {
    s.barycentric = {0, 1 - t1, t1};
  } else {
    s.barycentric = {t2, 0, 1 - t2};
  }
  s.point = s.barycentric[0] * a + s.barycentric[1] * b + s.barycentric[2] * c;
  s.squared_distance = (s.point - p).squaredNorm();
  return s;
}

double box_squared_distance(const Eigen::Vector3d& p, const std::array<float, 3>& lo,
                            const std::array<float, 3>& hi) {
  const Eigen::Vector3d l = Eigen::Map<const Eigen::Vector3f>(lo.data()).cast<double>();
  const Eigen::Vector3d h = Eigen::Map<const Eigen::Vector3f>(hi.data()).cast<double>();
  return (l - p).cwiseMax(p - h).cwiseMax(0.0).squaredNorm();
}

// The float at or below x, and at or above it (a box rounded outwards; past float's range,
// the infinities).
constexpr float kFloatMax = std::numeric_limits<float>::max();
float float_below(double x) {
  if (!(x >= -kFloatMax)) return -std::numeric_limits<float>::infinity();
  if (x > kFloatMax) return kFloatMax;
  const auto f = static_cast<float>(x);
  return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                    : f;
}
float float_above(double x) {
  if (!(x <= kFloatMax)) return std::numeric_limits<float>::infinity();
  if (x < -kFloatMax) return -kFloatMax;
  const auto f = static_cast<float>(x);
  return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

}  // namespace

SurfacePoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const double n2 = ab.cross(ac).squaredNorm();
  // Relative test: below this the region denominators lose all precision.
  if (!(n2 > 1e-24 * ab.squaredNorm() * ac.squaredNorm())) {
    return closest_on_degenerate(p, a, b, c);
  }
  // Voronoi regions of the corners, then the edges, then the interior (all denominators are
  // squared edge lengths or n2, positive here).
  SurfacePoint s;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  const double vc = d1 * d4 - d3 * d2;
  const double vb = d5 * d2 - d1 * d6;
  const double va = d3 * d6 - d5 * d4;
  if (d1 <= 0 && d2 <= 0) {
    s.barycentric = {1, 0, 0};
  } else if (d3 >= 0 && d4 <= d3) {
    s.barycentric = {0, 1, 0};
  } else if (d6 >= 0 && d5 <= d6) {
    s.barycentric = {0, 0, 1};
  } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    s.barycentric = {1 - t, t, 0};
  } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    s.barycentric = {1 - t, 0, t};
  } else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    s.barycentric = {0, 1 - t, t};
  } else {
    const double inv = 1.0 / (va + vb + vc);
    const double v = vb * inv, w = vc * inv;
    s.barycentric = {1 - v - w, v, w};
  }
  s.point = s.barycentric[0] * a + s.barycentric[1] * b + s.barycentric[2] * c;
  s.squared_distance = (s.point - p).squaredNorm();
  return s;
}

TriangleBvh::TriangleBvh(std::vector<Eigen::Vector3d> points,
                         std::vector<std::array<std::uint32_t, 3>> triangles)
    : own_points_(std::move(points)),
      own_triangles_(std::move(triangles)),
      points_(own_points_),
      triangles_(own_triangles_) {
  check_indices();
  build();
}

TriangleBvh TriangleBvh::viewing(std::span<const Eigen::Vector3d> points,
                                 std::span<const std::array<std::uint32_t, 3>> triangles) {
  TriangleBvh bvh;
  bvh.points_ = points;
  bvh.triangles_ = triangles;
  bvh.check_indices();
  bvh.build();
  return bvh;
}

TriangleBvh::TriangleBvh(const TriMesh& mesh) {
  own_points_.reserve(mesh.n_vertices());
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    own_points_.push_back(to_eigen(mesh.point(OpenMesh::VertexHandle(static_cast<int>(i)))));
  }
  own_triangles_.reserve(mesh.n_faces());
  source_face_.reserve(mesh.n_faces());
  for (auto f : mesh.all_faces()) {
    if (mesh.status(f).deleted()) continue;
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      if (k < 3) t[k] = static_cast<std::uint32_t>(v.idx());
      ++k;
    }
    if (k != 3) continue;  // not a triangle (cannot happen in a TriMesh)
    own_triangles_.push_back(t);
    source_face_.push_back(static_cast<std::uint32_t>(f.idx()));
  }
  points_ = own_points_;
  triangles_ = own_triangles_;
  build();
}

void TriangleBvh::check_ignored(std::span<const std::uint8_t> ignored) const {
  if (ignored.size() != triangles_.size()) {
    throw std::invalid_argument("TriangleBvh: ignored needs one flag per triangle");
  }
}

void TriangleBvh::check_indices() const {
  for (const auto& t : triangles_) {
    if (t[0] >= points_.size() || t[1] >= points_.size() || t[2] >= points_.size()) {
      throw std::invalid_argument("TriangleBvh: triangle corner index out of range");
    }
  }
}

void TriangleBvh::build() {
  const std::size_t n = triangles_.size();
  nodes_.clear();
  leaf_triangles_.clear();
  if (n == 0) return;
  // Only the centroids are kept per triangle (they order the splits); boxes are made bottom-up
  // from the points, leaves first, so no per-triangle box array lives through the build (on a
  // million triangles those were 53 MB at the reference's memory peak).
  std::vector<Eigen::Vector3d> centroid(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t t = r.begin(); t != r.end(); ++t) {
                        const auto& a = points_[triangles_[t][0]];
                        const auto& b = points_[triangles_[t][1]];
                        const auto& c = points_[triangles_[t][2]];
                        centroid[t] = (a + b + c) / 3.0;
                      }
                    });
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  nodes_.resize(median_split_tree_nodes(n, kLeafSize));

  // Depth-first layout: the left child of a node is the node right after it, the right child
  // follows the left subtree, whose size median_split_tree_nodes knows in advance. So the two
  // subtrees of a large range are built in parallel, each into its own slots, and the nodes
  // come out the same for any thread count. The ranges of `order` they sort are disjoint.
  struct Builder {
    std::span<const Eigen::Vector3d> points;
    std::span<const std::array<std::uint32_t, 3>> triangles;
    const std::vector<Eigen::Vector3d>& centroid;
    std::vector<std::uint32_t>& order;
    std::vector<Node>& nodes;

    void operator()(std::uint32_t begin, std::uint32_t end, std::uint32_t index) const {
      Node node;
      const std::uint32_t count = end - begin;
      if (count <= kLeafSize) {
        Eigen::Vector3d lo = points[triangles[order[begin]][0]], hi = lo;
        for (std::uint32_t i = begin; i < end; ++i) {
          for (std::uint32_t v : triangles[order[i]]) {
            lo = lo.cwiseMin(points[v]);
            hi = hi.cwiseMax(points[v]);
          }
        }
        for (int k = 0; k < 3; ++k) {
          node.lo[k] = float_below(lo[k]);
          node.hi[k] = float_above(hi[k]);
        }
        // Leaves come left to right, so a leaf's range of `order` is its leaf order.
        node.first = begin;
        node.count = count;
        nodes[index] = node;
        return;
      }
      Eigen::Vector3d clo = centroid[order[begin]], chi = clo;
      for (std::uint32_t i = begin + 1; i < end; ++i) {
        clo = clo.cwiseMin(centroid[order[i]]);
        chi = chi.cwiseMax(centroid[order[i]]);
      }
      int axis = 0;
      (chi - clo).maxCoeff(&axis);
      const std::uint32_t mid = begin + count / 2;
      std::nth_element(
          order.begin() + begin, order.begin() + mid, order.begin() + end,
          [&](std::uint32_t x, std::uint32_t y) { return centroid[x][axis] < centroid[y][axis]; });
      const auto left = index + 1;
      const auto right =
          static_cast<std::uint32_t>(left + median_split_tree_nodes(mid - begin, kLeafSize));
      if (count >= kParallelRange) {
        tbb::parallel_invoke([&] { (*this)(begin, mid, left); }, [&] { (*this)(mid, end, right); });
      } else {
        (*this)(begin, mid, left);
        (*this)(mid, end, right);
      }
      for (int k = 0; k < 3; ++k) {
        node.lo[k] = std::min(nodes[left].lo[k], nodes[right].lo[k]);
        node.hi[k] = std::max(nodes[left].hi[k], nodes[right].hi[k]);
      }
      node.first = right;
      nodes[index] = node;
    }
  };
  Builder{points_, triangles_, centroid, order, nodes_}(0, static_cast<std::uint32_t>(n), 0);
  leaf_triangles_ = std::move(order);
}

SurfacePoint TriangleBvh::closest_point(const Eigen::Vector3d& p) const {
  assert(!empty());
  SurfacePoint best;
  closest_point_within(p, std::numeric_limits<double>::infinity(), best);
  return best;
}

template <typename Skip, typename Visit>
void TriangleBvh::walk_nearer_first(const Eigen::Vector3d& p, Skip&& skip, Visit&& visit) const {
  // Depth is at most log2(n) + 1 for median splits; two entries per level.
  struct Entry {
    std::uint32_t node;
    double distance;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, box_squared_distance(p, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (skip(e.distance)) continue;
    const Node& node = nodes_[e.node];
    if (node.count > 0) {
      if (visit(node)) return;
      continue;
    }
    const std::uint32_t left = e.node + 1, right = node.first;
    const double dl = box_squared_distance(p, nodes_[left].lo, nodes_[left].hi);
    const double dr = box_squared_distance(p, nodes_[right].lo, nodes_[right].hi);
    // Nearer child on top of the stack, so it is searched first (and tightens a bound first).
    if (dl <= dr) {
      stack[top++] = {right, dr};
      stack[top++] = {left, dl};
    } else {
      stack[top++] = {left, dl};
      stack[top++] = {right, dr};
    }
  }
}

bool TriangleBvh::closest_point_within(const Eigen::Vector3d& p, double max_squared_distance,
                                       SurfacePoint& out) const {
  return closest_within(p, max_squared_distance, out, [](std::uint32_t) { return false; });
}

bool TriangleBvh::closest_point_within(const Eigen::Vector3d& p, double max_squared_distance,
                                       SurfacePoint& out,
                                       std::span<const std::uint8_t> ignored) const {
  check_ignored(ignored);
  return closest_within(p, max_squared_distance, out,
                        [&](std::uint32_t id) { return ignored[id] != 0; });
}

bool TriangleBvh::any_within(const Eigen::Vector3d& p, double max_squared_distance) const {
  return any_within_unless(p, max_squared_distance, [](std::uint32_t) { return false; });
}

bool TriangleBvh::any_within(const Eigen::Vector3d& p, double max_squared_distance,
                             std::span<const std::uint8_t> ignored) const {
  check_ignored(ignored);
  return any_within_unless(p, max_squared_distance,
                           [&](std::uint32_t id) { return ignored[id] != 0; });
}

template <typename Ignored>
bool TriangleBvh::closest_within(const Eigen::Vector3d& p, double max_squared_distance,
                                 SurfacePoint& out, Ignored&& ignored) const {
  if (nodes_.empty()) return false;
  double best = max_squared_distance;
  bool found = false;
  walk_nearer_first(
      p,
      [&](double distance) {
        // A box at the best distance may still hold a tie of lower index; the margin keeps the
        // box distance's own rounding from cutting such a tie off.
        return distance > best * (1 + 1e-12) || (distance >= best && !found);
      },
      [&](const Node& leaf) {
        for (std::uint32_t i = leaf.first; i < leaf.first + leaf.count; ++i) {
          const std::uint32_t id = leaf_triangles_[i];
          if (ignored(id)) continue;
          const auto& t = triangles_[id];
          SurfacePoint s =
              closest_point_on_triangle(p, points_[t[0]], points_[t[1]], points_[t[2]]);
          if (s.squared_distance < best ||
              (found && s.squared_distance == best && id < out.triangle)) {
            best = s.squared_distance;
            s.triangle = id;
            out = s;
            found = true;
          }
        }
        return false;
      });
  return found;
}

template <typename Ignored>
bool TriangleBvh::any_within_unless(const Eigen::Vector3d& p, double max_squared_distance,
                                    Ignored&& ignored) const {
  if (nodes_.empty()) return false;
  // The boxes closest_point_within skips before it has found anything, in the same order.
  bool found = false;
  walk_nearer_first(
      p, [&](double distance) { return distance >= max_squared_distance; },
      [&](const Node& leaf) {
        for (std::uint32_t i = leaf.first; i < leaf.first + leaf.count; ++i) {
          const std::uint32_t id = leaf_triangles_[i];
          if (ignored(id)) continue;
          const auto& t = triangles_[id];
          if (closest_point_on_triangle(p, points_[t[0]], points_[t[1]], points_[t[2]])
                  .squared_distance < max_squared_distance) {
            found = true;
            return true;
          }
        }
        return false;
      });
  return found;
}

}  // namespace acsmesh
