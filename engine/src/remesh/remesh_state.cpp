// Geometric tests and metric lengths shared by the remeshing operators.

#include "remesh/remesh_state.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "mesh/growth_room.hpp"

namespace acsmesh::remesh_ops {

RemeshState::RemeshState(TriMesh& m, const ReferenceGeometry& reference,
                         const ControlSpace& control, const RemeshParameters& params)
    : mesh(m),
      ref(reference),
      cs(control),
      p(params),
      cos_max_normal_angle(std::cos(params.max_normal_angle_degrees * M_PI / 180.0)),
      feature_chord_tolerance(params.hausdorff_tolerance > 0
                                  ? params.hausdorff_tolerance
                                  : params.feature_chord_relative * reference.diagonal()),
      input_points(reference.input_points()),
      input_triangles(reference.input_triangles()) {
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_face_status();
  // Face normals are computed for the output only (remesh_loop.cpp): no step reads them, and
  // kept through the loop they were 27 MB on bunny_loop2. (triangulate_polygons gives none.)
  if (mesh.has_face_normals()) mesh.release_face_normals();
  mesh.add_property(vdata);
  mesh.add_property(edata);
  // Room for the first sweep's splits (growth_room.hpp): the per-vertex data is the largest
  // array of the start mesh.
  give_new_property_room(mesh, vdata);
  give_new_property_room(mesh, edata);
}

PackedSymmetricMatrix3 RemeshState::tinv_at(const Eigen::Vector3d& q) const {
  // The closed-form 3×3 inverse of the SPD T is several times cheaper than
  // Metric::inverse_length_form's eigendecomposition and agrees with it to rounding for the
  // anisotropies a metric has; the eigendecomposition stays as the fallback.
  const Metric metric = cs.metric_at(q);
  const Eigen::Matrix3d& t = metric.length_form();
  const auto symmetric_part = [](const Eigen::Matrix3d& m) {
    return PackedSymmetricMatrix3(0.5 * (m + m.transpose()));
  };
  const double det = t.determinant();
  if (det > 0 && std::isfinite(det)) {
    const Eigen::Matrix3d inv = t.inverse();
    if (inv.allFinite()) return symmetric_part(inv);
  }
  return symmetric_part(metric.inverse_length_form());
}

double RemeshState::edge_length(OpenMesh::EdgeHandle e) const {
  const auto h = mesh.halfedge_handle(e, 0);
  const auto a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
  return metric_length(vd(a).tinv, vd(b).tinv, pos(a), pos(b));
}

double RemeshState::alpha(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c, const Eigen::Matrix3d& tmean,
                          const Eigen::Vector3d& ref_normal) {
  const Eigen::Vector3d ma = tmean * a, mb = tmean * b, mc = tmean * c;
  const Eigen::Vector3d cross = (mb - ma).cross(mc - ma);
  const double sum = (mb - ma).squaredNorm() + (mc - mb).squaredNorm() + (ma - mc).squaredNorm();
  if (!(sum > 0)) return -1.0;
  // The sign of the physical triangle against the reference normal decides inversion; T⁻¹ is
  // SPD so it keeps the orientation.
  const double sign = (b - a).cross(c - a).dot(ref_normal) >= 0 ? 1.0 : -1.0;
  return sign * 2.0 * std::sqrt(3.0) * cross.norm() / sum;
}

bool RemeshState::triangle_ok(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c, const VertexData& da, const VertexData& db,
                              const VertexData& dc, double& quality) const {
  quality = -1.0;
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double len2 =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double area2 = n.norm();
  if (!(area2 > 1e-12 * len2) || !(len2 > 0)) return false;
  Eigen::Vector3d rn = da.unit_normal() + db.unit_normal() + dc.unit_normal();
  if (!(rn.norm() > 0)) return false;
  rn.normalize();
  if (n.dot(rn) < cos_max_normal_angle * area2) return false;
  // Every corner's own reference normal must also see the triangle's front side, so that a
  // triangle spanning a sharp crease cannot fold over it.
  // The input facet under each free corner must see it from the front as well: vertex normals
  // of patches can miss a fold of the input that its facets show. A facet turned against all its
  // neighbours (a folded sliver of a scan) does not count when the surface around it sees the
  // triangle from the front, as in the quality report's inversion count. (Feature vertices sit
  // on several facets, their hint is just one of them.)
  // Tilted: more than ~45° from a corner's reference normal (the wedge test below).
  constexpr double kTiltedCos = 0.7;
  bool tilted = false;
  for (const VertexData* d : {&da, &db, &dc}) {
    const double facing = n.dot(d->unit_normal());
    if (facing <= 0) return false;
    tilted |= facing < kTiltedCos * area2;
    const bool free_vertex = !d->corner && d->curve == kNoCurve;
    if (free_vertex && d->triangle < input_triangles.triangle_count() &&
        dot_input_facet(n, d->triangle) <= 0 &&
        (!folded_facets_tolerated || n.dot(ref.surrounding_normal(d->triangle)) <= 0)) {
      return false;
    }
  }
  // A triangle at a feature vertex, or tilted more than ~45° from a corner's reference normal,
  // may cut across a thin wedge of the input (a lip whose sheets meet at a sharp angle): it must
  // not face against the input facet nearest its centroid and the surface around that facet,
  // as the quality report counts inversion (docs/quality.md). Feature triangles search globally
  // (a local descent from their hint can settle on the wedge's other sheet); tilted ones
  // locally from a corner's facet, since testing every triangle doubled the remesh time. The
  // tilted case removed the one inverted triangle camelhead had at --hausdorff 2e-3 and 3e-3.
  const bool at_feature = da.corner || da.curve != kNoCurve || db.corner || db.curve != kNoCurve ||
                          dc.corner || dc.curve != kNoCurve;
  if (at_feature || tilted) {
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    const SurfaceProjection sp =
        at_feature ? ref.closest_on_input(centroid) : ref.closest_on_input(centroid, da.triangle);
    if (sp.triangle < input_triangles.triangle_count() && dot_input_facet(n, sp.triangle) < 0 &&
        n.dot(ref.surrounding_area_normal(sp.triangle)) < 0) {
      return false;
    }
  }
  quality = alpha(a, b, c, PackedSymmetricMatrix3::mean(da.tinv, db.tinv, dc.tinv), rn);
  return quality > 0;
}

double RemeshState::face_alpha(OpenMesh::FaceHandle f) const {
  auto it = mesh.cfv_iter(f);
  const auto a = *it, b = *++it, c = *++it;
  Eigen::Vector3d rn = vd(a).unit_normal() + vd(b).unit_normal() + vd(c).unit_normal();
  return alpha(pos(a), pos(b), pos(c),
               PackedSymmetricMatrix3::mean(vd(a).tinv, vd(b).tinv, vd(c).tinv), rn);
}

bool RemeshState::feature_chord_ok(std::uint32_t curve, const Eigen::Vector3d& a,
                                   const VertexData& da, const Eigen::Vector3d& b,
                                   const VertexData& db) const {
  if (curve == kNoCurve || !(feature_chord_tolerance > 0)) return true;
  const std::vector<std::uint32_t>& chain = ref.curve_vertices(curve);
  if (chain.size() < 3) return true;
  const std::uint32_t sa =
      ref.project_to_curve(curve, a, da.curve == curve ? da.segment : kNoSegment).segment;
  const std::uint32_t sb =
      ref.project_to_curve(curve, b, db.curve == curve ? db.segment : kNoSegment).segment;
  // Chain vertices strictly inside the span: segment i runs chain[i] .. chain[i+1]; a closed
  // chain (first repeated last) is walked the shorter way round.
  const std::size_t segments = chain.size() - 1;
  std::size_t lo = std::min(sa, sb), hi = std::max(sa, sb);
  if (lo >= segments || hi >= segments) return true;
  std::size_t first = lo + 1, count = hi - lo;
  if (ref.curve_is_closed(curve) && 2 * (hi - lo) > segments) {
    first = hi + 1;
    count = segments - (hi - lo);
  }
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector3d& q = input_points[chain[(first + k) % segments]];
    if (distance_to_segment(q, a, b) > feature_chord_tolerance) return false;
  }
  return true;
}

bool RemeshState::near_input(const Eigen::Vector3d& q, std::uint32_t hint) const {
  if (!(p.hausdorff_tolerance > 0)) return true;
  return ref.near_input(q, p.hausdorff_tolerance, hint);
}

bool RemeshState::chord_near_input(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   std::uint32_t hint) const {
  std::array<double, 3> bounds;
  return chord_near_input(a, b, hint, nullptr, 0.0, bounds);
}

bool RemeshState::chord_near_input(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   std::uint32_t hint, const std::array<double, 3>* known,
                                   double a_moved, std::array<double, 3>& bounds) const {
  bounds.fill(0.0);
  if (!(p.hausdorff_tolerance > 0)) return true;
  const Eigen::Vector3d ab = b - a;
  const double tol = p.hausdorff_tolerance;
  // The quarter points start their walks where the midpoint's ended, a triangle or two away.
  std::uint32_t at_mid = hint;
  for (int i : {1, 0, 2}) {
    const double t = kChordGuardFractions[i];
    if (known) {
      const double grown = (*known)[i] + (1 - t) * a_moved;
      if (grown <= tol) {
        bounds[i] = grown;
        continue;
      }
    }
    const bool mid = i == 1;
    if (!ref.near_input(a + t * ab, tol, mid ? hint : at_mid, mid ? &at_mid : nullptr,
                        &bounds[i])) {
      return false;
    }
  }
  return true;
}

bool RemeshState::chord_no_farther_than_replaced(const Eigen::Vector3d& q, const Eigen::Vector3d& r,
                                                 const Eigen::Vector3d& x,
                                                 std::uint32_t hint) const {
  const double tol = p.hausdorff_tolerance;
  if (!(tol > 0)) return true;
  for (double t : kChordGuardFractions) {
    const Eigen::Vector3d now = q + t * (x - q);
    const Eigen::Vector3d before = r + t * (x - r);
    // The new point's distance from a local search (never below the true one), the replaced
    // point's from the global one (exact), so the test errs towards refusing.
    const double d_now = (ref.closest_on_input(now, hint).point - now).norm();
    const double d_before = (ref.closest_on_input(before).point - before).norm();
    if (!(d_now <= std::max(tol, d_before))) return false;
  }
  return true;
}

VertexData RemeshState::make_vertex_data(const Eigen::Vector3d& q, const Eigen::Vector3d& normal,
                                         std::uint32_t triangle, std::uint32_t curve,
                                         std::uint32_t segment) const {
  VertexData d;
  d.tinv = tinv_at(q);
  d.set_normal(normal);
  d.triangle = triangle;
  d.curve = curve;
  d.segment = segment;
  d.corner = false;
  return d;
}

bool place_moved_vertex(const RemeshState& s, OpenMesh::VertexHandle v,
                        const Eigen::Vector3d& target, Eigen::Vector3d& q, VertexData& dq) {
  const VertexData& d = s.vd(v);
  const Eigen::Vector3d p = s.pos(v);
  if (d.curve != kNoCurve) {
    const CurveProjection c = s.ref.project_to_curve(d.curve, target, d.segment);
    q = c.point;
    dq = s.make_vertex_data(q, d.unit_normal(), c.triangle != kNoTriangle ? c.triangle : d.triangle,
                            d.curve, c.segment);
  } else {
    const Eigen::Vector3d n = d.unit_normal();
    const Eigen::Vector3d t = target - n * n.dot(target - p);
    const SurfaceProjection sp = s.ref.project_to_surface(t, d.triangle);
    q = sp.point;
    dq = s.make_vertex_data(q, sp.normal, sp.triangle, kNoCurve, kNoSegment);
  }
  return q.allFinite() && (q - p).squaredNorm() > 0;
}

}  // namespace acsmesh::remesh_ops
