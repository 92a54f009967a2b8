#pragma once
// ReferenceGeometry: the local reference surfaces and curves of a prepared input (paper §2
// step 3). Polygons are grouped into patches: a seed polygon and its neighbours across
// non-feature edges share one quadric fitted over the seed's face neighbourhood (never across
// features) that approximates it within a tolerance measured in the control-space metric.
// Feature curves are the chains of boundary/sharp input edges between corners (closed loops
// allowed), each evaluated by local quadratic fits along the chain.
// Remeshing places every new or moved vertex with these projections (docs/remeshing.md).

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "acsmesh/mesh_types.hpp"

namespace acsmesh {

class ControlSpace;
struct PreparedMesh;
struct TriangulatedMesh;
class TriangleBvh;

struct ReferenceOptions {
  // Patch fit error allowed, in metric length units along the fit normal (the authors' 0.15).
  double tolerance = 0.15;
  // The quadric may also deviate from the input triangles by at most this fraction of the
  // bounding-box diagonal D, so that projecting onto it keeps the Hausdorff distance small.
  double max_deviation_relative = 5e-4;
  // Rings of input faces gathered around a polygon for its patch (fewer when the fit fails).
  int patch_layers = 2;
  // A patch gathering more faces than this is fitted on its nearest faces only.
  int max_patch_faces = 64;
  // Chain points on each side of the nearest segment used by a local curve fit.
  int curve_fit_points_each_side = 2;
};

inline constexpr std::uint32_t kNoTriangle = std::numeric_limits<std::uint32_t>::max();
inline constexpr std::uint32_t kNoCurve = std::numeric_limits<std::uint32_t>::max();
inline constexpr std::uint32_t kNoSegment = std::numeric_limits<std::uint32_t>::max();

// A point on the reference surface with its unit normal and the input triangle it lies over.
struct SurfaceProjection {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  std::uint32_t triangle = kNoTriangle;
  bool on_patch = false;  // true: on the patch quadric; false: nearest point on the triangles
};

// A point on a feature curve: position, unit tangent along the chain, and the chain segment.
struct CurveProjection {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();
  std::uint32_t segment = 0;  // index into the curve's chain (vertex segment .. segment+1)
  std::uint32_t triangle = kNoTriangle;        // an input triangle incident to that segment
  std::uint32_t other_triangle = kNoTriangle;  // the one on its other side (none on a boundary)
  bool on_fit = false;                         // true: on the fitted curve; false: on the polyline
};

struct ReferenceStats {
  std::size_t patches = 0, patches_fitted = 0, curves = 0, closed_curves = 0;
  double seconds = 0.0;
};

// Unit normal of triangle a, b, c by the right-hand rule; zero for a degenerate one. Every
// input facet normal of the reference is computed with it, bit for bit alike.
inline Eigen::Vector3d unit_triangle_normal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : n;
}

// The first half of a ReferenceGeometry, read from the prepared mesh alone: the polygons
// grouped into patches (a seed polygon and its neighbours each) and each patch's quadric,
// fitted in parallel. The pipeline fits them before it triangulates, so that the prepared
// mesh is freed before the triangulated copy is indexed: on bunny_loop2 the prepared mesh,
// the start mesh and the patches side by side were the pipeline's memory peak.
class ReferencePatches {
 public:
  ReferencePatches(const PreparedMesh& prepared, const ControlSpace& cs,
                   const ReferenceOptions& options = {});
  ~ReferencePatches();
  ReferencePatches(ReferencePatches&&) noexcept;
  ReferencePatches& operator=(ReferencePatches&&) noexcept;

 private:
  friend class ReferenceGeometry;
  struct Data;
  std::unique_ptr<Data> d_;
};

class ReferenceGeometry {
 public:
  // Fits the patches (ReferencePatches), then builds the rest from the triangulated input.
  ReferenceGeometry(const PreparedMesh& prepared, const TriangulatedMesh& triangles,
                    const ControlSpace& cs, const ReferenceOptions& options = {});
  // The second half: the triangles' search structures (a BVH, vertex-to-triangle lists) and
  // the feature curves, around patches fitted to the prepared mesh `triangles` was made of
  // (which need not exist any more).
  ReferenceGeometry(ReferencePatches patches, const TriangulatedMesh& triangles);
  ~ReferenceGeometry();
  ReferenceGeometry(ReferenceGeometry&&) noexcept;
  ReferenceGeometry& operator=(ReferenceGeometry&&) noexcept;

  // Projection of p onto the surface near input triangle `hint` (kNoTriangle: global search):
  // the patch quadric when it stays within the patch's validity, else the nearest point on the
  // input triangles. Thread safe.
  SurfaceProjection project_to_surface(const Eigen::Vector3d& p,
                                       std::uint32_t hint_triangle = kNoTriangle) const;
  // Nearest point of the input triangles to p (local search from hint, else global). Thread safe.
  SurfaceProjection closest_on_input(const Eigen::Vector3d& p,
                                     std::uint32_t hint_triangle = kNoTriangle) const;
  // Whether closest_on_input(p, hint) lies within `tolerance` of p; stops searching at the first
  // input triangle found within it, which it stores in *found when given (a hint for points
  // nearby), and its distance from p in *distance (an upper bound of p's distance from the
  // input). Thread safe.
  bool near_input(const Eigen::Vector3d& p, double tolerance,
                  std::uint32_t hint_triangle = kNoTriangle, std::uint32_t* found = nullptr,
                  double* distance = nullptr) const;
  // Projection of p onto feature curve `curve` on its fitted curve; falls back to the polyline.
  // hint_segment (a previous CurveProjection::segment) makes it a local walk along the chain.
  CurveProjection project_to_curve(std::uint32_t curve, const Eigen::Vector3d& p,
                                   std::uint32_t hint_segment = kNoSegment) const;

  // Curve of a feature edge of the triangulated input (kNoCurve for a non-feature edge).
  std::uint32_t curve_of_input_edge(OpenMesh::EdgeHandle e) const;
  // Curve of a feature vertex of the triangulated input that is not a corner (else kNoCurve).
  std::uint32_t curve_of_input_vertex(OpenMesh::VertexHandle v) const;
  std::uint32_t curve_count() const;
  bool curve_is_closed(std::uint32_t curve) const;
  // The chain of input vertex indices of a curve (closed curves repeat the first at the end).
  const std::vector<std::uint32_t>& curve_vertices(std::uint32_t curve) const;
  std::uint32_t triangle_count() const;
  // The input triangles (the triangulated mesh's, in its face and corner order) in a BVH.
  const TriangleBvh& input_triangles() const;
  // Unit normal of input triangle t (unit_triangle_normal of its corners; computed, not
  // stored: on bunny_loop2 a stored copy was 27 MB at the remesh's memory peak).
  Eigen::Vector3d triangle_normal(std::uint32_t t) const;
  // Sum of the unit normals of the input triangles at t's corners, t's own included: the way
  // the surface around t faces. A folded sliver (t turned against all its neighbours) faces
  // against it.
  Eigen::Vector3d surrounding_normal(std::uint32_t t) const;
  // The same with area weights (the quality report's sum of its corners' area-weighted normals).
  Eigen::Vector3d surrounding_area_normal(std::uint32_t t) const;
  // Points of the triangulated input, indexed by its vertex indices.
  std::span<const Eigen::Vector3d> input_points() const;
  double diagonal() const;
  const ReferenceStats& stats() const;

 private:
  struct Data;
  std::unique_ptr<Data> d_;
};

}  // namespace acsmesh
