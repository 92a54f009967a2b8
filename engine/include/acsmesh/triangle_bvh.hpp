#pragma once
// TriangleBvh: a bounding-volume hierarchy over a triangle set for exact closest-point queries
// (projection fallback of the remesher, Hausdorff distances of the quality report).
// Built once by median splits over triangle centroids into a flat node array; queries are const
// and thread-safe (each call keeps its own traversal stack).

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "acsmesh/mesh_types.hpp"

namespace acsmesh {

// Closest point on a triangle set.
struct SurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // the point on the surface
  std::uint32_t triangle = 0;                       // index of the triangle it lies on
  double squared_distance = 0;                      // to the query
  // Barycentric coordinates of point in triangle(triangle) (sum 1, each in [0, 1]).
  Eigen::Vector3d barycentric = Eigen::Vector3d(1, 0, 0);
};

// Exact closest point of p on the triangle (a, b, c); never NaN for zero-area triangles.
SurfacePoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

class TriangleBvh {
 public:
  // Most triangles in a leaf. Median splits leave 4–8: half the nodes of 2–4 (bunny_loop2's
  // 1.1 M triangles: 31 instead of 59 MB of nodes), a faster build and no slower queries.
  static constexpr std::uint32_t kLeafSize = 8;

  TriangleBvh() = default;
  // Triangles index points; std::invalid_argument when an index is >= points.size().
  TriangleBvh(std::vector<Eigen::Vector3d> points,
              std::vector<std::array<std::uint32_t, 3>> triangles);
  // All vertices of mesh (same indices) and its non-deleted faces; source_face() maps back.
  explicit TriangleBvh(const TriMesh& mesh);
  // Indexes arrays the caller owns instead of copying them (large inputs): they must outlive
  // the BVH unchanged. std::invalid_argument as for the copying constructor.
  static TriangleBvh viewing(std::span<const Eigen::Vector3d> points,
                             std::span<const std::array<std::uint32_t, 3>> triangles);
  // Not copyable (it may view its arrays); moving keeps the views valid.
  TriangleBvh(const TriangleBvh&) = delete;
  TriangleBvh& operator=(const TriangleBvh&) = delete;
  TriangleBvh(TriangleBvh&&) noexcept = default;
  TriangleBvh& operator=(TriangleBvh&&) noexcept = default;

  // Exact closest point on the triangle set; precondition !empty().
  SurfacePoint closest_point(const Eigen::Vector3d& p) const;
  // As closest_point, but only looks for points closer than sqrt(max_squared_distance);
  // returns false (and leaves out untouched) when there is none. Of triangles at the same
  // distance the lowest index wins, so the answer does not depend on the order of the search.
  bool closest_point_within(const Eigen::Vector3d& p, double max_squared_distance,
                            SurfacePoint& out) const;
  // Whether closest_point_within(p, max_squared_distance, ·) would find a point, without
  // finding the closest: it stops at the first triangle closer than that.
  bool any_within(const Eigen::Vector3d& p, double max_squared_distance) const;
  // The same two queries over the triangles t with ignored[t] == 0 only (ignored has one entry
  // per triangle, else std::invalid_argument): the set's other triangles as if they were not
  // there.
  bool closest_point_within(const Eigen::Vector3d& p, double max_squared_distance,
                            SurfacePoint& out, std::span<const std::uint8_t> ignored) const;
  bool any_within(const Eigen::Vector3d& p, double max_squared_distance,
                  std::span<const std::uint8_t> ignored) const;

  // True when there is no triangle.
  bool empty() const { return triangles_.empty(); }
  // Number of triangles.
  std::size_t triangle_count() const { return triangles_.size(); }
  // Vertex indices of triangle t (in the constructor's order).
  const std::array<std::uint32_t, 3>& triangle(std::size_t t) const { return triangles_[t]; }
  // Point i.
  const Eigen::Vector3d& point(std::size_t i) const { return points_[i]; }
  std::span<const Eigen::Vector3d> points() const { return points_; }
  // Number of points.
  std::size_t point_count() const { return points_.size(); }
  // Face index in the source TriMesh of triangle t (t itself for the vector constructor).
  std::uint32_t source_face(std::size_t t) const {
    return source_face_.empty() ? static_cast<std::uint32_t>(t) : source_face_[t];
  }
  // Number of nodes of the hierarchy (for tests and statistics).
  std::size_t node_count() const { return nodes_.size(); }

 private:
  // A box's corners are rounded outwards to float: a box never shrinks, so it still bounds
  // its triangles, in 32 bytes a node where doubles took 56 (bunny_loop2: 13 MB through the
  // remesh's memory peak).
  struct Node {
    std::array<float, 3> lo{}, hi{};
    // Leaf: first leaf-order triangle and count (> 0). Inner: count = 0, first = right child
    // (the left child is the next node).
    std::uint32_t first = 0, count = 0;
  };
  void check_indices() const;
  void check_ignored(std::span<const std::uint8_t> ignored) const;
  void build();
  // Walks the tree from p, nearer child first: a node is skipped when skip(its box's squared
  // distance) says so, asked when it is popped (a bound tightened meanwhile counts); visit(leaf)
  // runs on each leaf reached and ends the walk by returning true.
  template <typename Skip, typename Visit>
  void walk_nearer_first(const Eigen::Vector3d& p, Skip&& skip, Visit&& visit) const;
  // The two queries, leaving out the triangles ignored(id) is true for.
  template <typename Ignored>
  bool closest_within(const Eigen::Vector3d& p, double max_squared_distance, SurfacePoint& out,
                      Ignored&& ignored) const;
  template <typename Ignored>
  bool any_within_unless(const Eigen::Vector3d& p, double max_squared_distance,
                         Ignored&& ignored) const;

  // Owned arrays (empty when viewing the caller's); points_ and triangles_ view either.
  std::vector<Eigen::Vector3d> own_points_;
  std::vector<std::array<std::uint32_t, 3>> own_triangles_;
  std::span<const Eigen::Vector3d> points_;
  std::span<const std::array<std::uint32_t, 3>> triangles_;
  std::vector<std::uint32_t> source_face_;
  std::vector<Node> nodes_;
  // Triangle ids in leaf order: 4 bytes a triangle where copied corners took 80 (leaf tests
  // read the corners through triangles_, with the same arithmetic).
  std::vector<std::uint32_t> leaf_triangles_;
};

}  // namespace acsmesh
