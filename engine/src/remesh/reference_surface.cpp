// Reference surfaces: quadric patches over groups of input polygons and projections onto the
// patches with a fallback to the nearest point of the input triangles.

#include <algorithm>
#include <array>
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

// Descent over vertex-adjacent input triangles from `hint` towards the nearest one. Returns
// false when it did not settle within its step limit (the caller then searches globally).
// `stop` is asked whenever `best` improves and ends the walk early when it says so.
// (Templated on the data type: ReferenceGeometry::Data is private to the class.)
template <typename Data, typename Stop>
bool descend(const Data& d, const Eigen::Vector3d& p, std::uint32_t hint, Candidate& best,
             Stop&& stop) {
  auto eval = [&](std::uint32_t t) {
    const auto& tri = d.triangles[t];
    const SurfacePoint sp =
        closest_point_on_triangle(p, d.points[tri[0]], d.points[tri[1]], d.points[tri[2]]);
    // Ties go to the lower triangle index so that results do not depend on visiting order.
    if (sp.squared_distance < best.d2 || (sp.squared_distance == best.d2 && t < best.t)) {
      best.d2 = sp.squared_distance;
      best.t = t;
      best.q = sp.point;
      return true;
    }
    return false;
  };
  eval(hint);
  if (stop(best)) return true;
  // Every triangle around a vertex in `done` has been evaluated already: evaluating it again
  // cannot change `best`, so a step only looks at the rings of vertices new to the walk.
  std::array<std::uint32_t, 6> done{};
  int n_done = 0;
  auto is_done = [&](std::uint32_t v) {
    for (int i = 0; i < n_done; ++i) {
      if (done[i] == v) return true;
    }
    return false;
  };
  constexpr int kMaxSteps = 256;
  for (int step = 0; step < kMaxSteps; ++step) {
    const std::uint32_t current = best.t;
    const auto& ct = d.triangles[current];
    // Keep only the previous centre's vertices that are still corners of this one.
    int kept = 0;
    for (int i = 0; i < n_done; ++i) {
      if (done[i] == ct[0] || done[i] == ct[1] || done[i] == ct[2]) done[kept++] = done[i];
    }
    n_done = kept;
    // Corners in order of distance to p, nearest first (ties keep their order): a walk that may
    // stop early finds a near triangle sooner, and the triangles a whole step evaluates are the
    // same in any order.
    std::array<std::uint32_t, 3> corners = ct;
    std::array<double, 3> d2;
    for (int i = 0; i < 3; ++i) d2[i] = (d.points[corners[i]] - p).squaredNorm();
    if (d2[1] < d2[0]) {
      std::swap(d2[0], d2[1]);
      std::swap(corners[0], corners[1]);
    }
    if (d2[2] < d2[1]) {
      std::swap(d2[1], d2[2]);
      std::swap(corners[1], corners[2]);
    }
    if (d2[1] < d2[0]) {
      std::swap(d2[0], d2[1]);
      std::swap(corners[0], corners[1]);
    }
    for (std::uint32_t v : corners) {
      if (is_done(v)) continue;
      for (std::uint32_t k = d.vertex_triangle_start[v]; k < d.vertex_triangle_start[v + 1]; ++k) {
        const std::uint32_t t = d.vertex_triangles[k];
        const auto& tri = d.triangles[t];
        if (is_done(tri[0]) || is_done(tri[1]) || is_done(tri[2])) continue;
        if (eval(t) && stop(best)) return true;
      }
      done[n_done++] = v;
    }
    if (best.t == current) return true;
  }
  return false;
}

}  // namespace

SurfaceProjection ReferenceGeometry::closest_on_input(const Eigen::Vector3d& p,
                                                      std::uint32_t hint) const {
  const Data& d = *d_;
  Candidate best;
  const bool local = hint < d.triangles.size() &&
                     descend(d, p, hint, best, [](const Candidate&) { return false; });
  if (!local && d.bvh && !d.bvh->empty()) {
    const SurfacePoint sp = d.bvh->closest_point(p);
    best.q = sp.point;
    best.t = sp.triangle;
    best.d2 = sp.squared_distance;
  }
  SurfaceProjection r;
  r.point = best.q;
  r.triangle = best.t;
  r.normal = best.t != kNoTriangle ? d.triangle_normal(best.t) : Eigen::Vector3d::UnitZ();
  r.on_patch = false;
  return r;
}

bool ReferenceGeometry::near_input(const Eigen::Vector3d& p, double tolerance, std::uint32_t hint,
                                   std::uint32_t* found, double* distance) const {
  const Data& d = *d_;
  // The local minimum closest_on_input settles on is no farther than any triangle the walk
  // has seen, so one seen within the tolerance answers the question.
  auto within = [&](const Candidate& c) { return std::sqrt(c.d2) <= tolerance; };
  Candidate best;
  if (hint < d.triangles.size() && descend(d, p, hint, best, within)) {
    if (found) *found = best.t;
    if (distance) *distance = std::sqrt(best.d2);
    return within(best);
  }
  if (!d.bvh || d.bvh->empty()) {
    if (distance) *distance = std::sqrt(best.d2);
    return within(best);
  }
  const SurfacePoint sp = d.bvh->closest_point(p);
  if (found) *found = sp.triangle;
  if (distance) *distance = std::sqrt(sp.squared_distance);
  return std::sqrt(sp.squared_distance) <= tolerance;
}

SurfaceProjection ReferenceGeometry::project_to_surface(const Eigen::Vector3d& p,
                                                        std::uint32_t hint) const {
  const Data& d = *d_;
  SurfaceProjection c = closest_on_input(p, hint);
  if (c.triangle == kNoTriangle) return c;
  const remesh_ops::Patch& patch = d.patches[d.triangle_patch[c.triangle]];
  if (!patch.fitted) return c;
  const Eigen::Vector3d q = patch.surface.project(c.point);
  if (!q.allFinite() || (q - c.point).norm() > patch.tolerance) return c;
  const Eigen::Vector3d n = patch.surface.normal_at(q);
  // The quadric is valid here only while it follows the input's orientation.
  if (!n.allFinite() || n.dot(c.normal) < 0.5) return c;
  c.point = q;
  c.normal = n;
  c.on_patch = true;
  return c;
}

}  // namespace acsmesh
