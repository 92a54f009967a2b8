// Reference surfaces: a quadric patch per input polygon and projections onto the patches with
// a fallback to the nearest point of the input triangles.

#include <algorithm>
#include <cmath>

#include "acsmesh/triangle_bvh.hpp"
#include "remesh/reference_data.hpp"

namespace acsmesh {

namespace {

struct Candidate {
  double d2 = std::numeric_limits<double>::infinity();
  std::uint32_t t = kNoTriangle;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
};

}  // namespace

SurfaceProjection ReferenceGeometry::closest_on_input(const Eigen::Vector3d& p,
                                                      std::uint32_t hint) const {
  const Data& d = *d_;
  auto eval = [&](std::uint32_t t, Candidate& best) {
    const auto& tri = d.triangles[t];
    const SurfacePoint sp =
        closest_point_on_triangle(p, d.points[tri[0]], d.points[tri[1]], d.points[tri[2]]);
    const Eigen::Vector3d& q = sp.point;
    const double d2 = sp.squared_distance;
    // Ties go to the lower triangle index so that results do not depend on visiting order.
    if (d2 < best.d2 || (d2 == best.d2 && t < best.t)) {
      best.d2 = d2;
      best.t = t;
      best.q = q;
      return true;
    }
    return false;
  };
  Candidate best;
  bool local = hint < d.triangles.size();
  if (local) {
    // Descent over vertex-adjacent triangles: from the hint towards the nearest triangle.
    eval(hint, best);
    constexpr int kMaxSteps = 256;
    int steps = 0;
    for (; steps < kMaxSteps; ++steps) {
      const std::uint32_t current = best.t;
      for (std::uint32_t v : d.triangles[current]) {
        for (std::uint32_t k = d.vertex_triangle_start[v]; k < d.vertex_triangle_start[v + 1];
             ++k) {
          eval(d.vertex_triangles[k], best);
        }
      }
      if (best.t == current) break;
    }
    if (steps == kMaxSteps) local = false;
  }
  if (!local && d.bvh && !d.bvh->empty()) {
    const SurfacePoint sp = d.bvh->closest_point(p);
    best.q = sp.point;
    best.t = sp.triangle;
    best.d2 = sp.squared_distance;
  }
  SurfaceProjection r;
  r.point = best.q;
  r.triangle = best.t;
  r.normal = best.t != kNoTriangle ? d.triangle_normals[best.t] : Eigen::Vector3d::UnitZ();
  r.on_patch = false;
  return r;
}

SurfaceProjection ReferenceGeometry::project_to_surface(const Eigen::Vector3d& p,
                                                        std::uint32_t hint) const {
  const Data& d = *d_;
  SurfaceProjection c = closest_on_input(p, hint);
  if (c.triangle == kNoTriangle) return c;
  const remesh_ops::Patch& patch = d.patches[d.triangle_patch[c.triangle]];
  if (!patch.ok) return c;
  const Eigen::Vector3d q = patch.fit.project(c.point);
  if (!q.allFinite() || (q - c.point).norm() > patch.tolerance) return c;
  const Eigen::Vector3d n = patch.fit.curvatures_at(q).normal;
  // The quadric is valid here only while it follows the input's orientation.
  if (!n.allFinite() || n.dot(c.normal) < 0.5) return c;
  c.point = q;
  c.normal = n;
  c.on_patch = true;
  return c;
}

}  // namespace acsmesh
