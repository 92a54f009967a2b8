// The remeshing loop: split, collapse, flip, smooth, repeated until (almost) no split or
// collapse is left, they stall, or the pass limit is reached; the mesh is compacted once per pass.

#include <chrono>
#include <cmath>
#include <string>

#include "acsmesh/input_error.hpp"
#include "acsmesh/polygon_triangulation.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/remesher.hpp"
#include "remesh/loop_convergence.hpp"
#include "remesh/remesh_state.hpp"

namespace acsmesh {

void RemeshParameters::validate() const {
  auto fail = [](const char* field, const std::string& why) {
    throw InputError(InputError::Kind::kInvalidParameter, "remesh parameters", field, why);
  };
  auto positive = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0)) fail(field, "must be a finite positive number");
  };
  positive("split_length", split_length);
  positive("split_length_boundary", split_length_boundary);
  positive("collapse_length", collapse_length);
  positive("collapse_length_boundary", collapse_length_boundary);
  // A split edge must not be short enough to collapse at once: 2·collapse < split.
  if (!(2 * collapse_length < split_length)) {
    fail("collapse_length", "must be below half of split_length");
  }
  if (!(2 * collapse_length_boundary < split_length_boundary)) {
    fail("collapse_length_boundary", "must be below half of split_length_boundary");
  }
  if (max_passes < 0 || max_passes > 1000) fail("max_passes", "must be in [0, 1000]");
  if (smoothing_steps < 0 || smoothing_steps > 100) fail("smoothing_steps", "must be in [0, 100]");
  if (!(std::isfinite(hausdorff_tolerance) && hausdorff_tolerance >= 0)) {
    fail("hausdorff_tolerance", "must be a finite number >= 0");
  }
  if (!(std::isfinite(feature_chord_relative) && feature_chord_relative >= 0)) {
    fail("feature_chord_relative", "must be a finite number >= 0");
  }
  if (!(min_quality >= 0 && min_quality < 1)) fail("min_quality", "must be in [0, 1)");
  if (!(max_normal_angle_degrees > 0 && max_normal_angle_degrees < 90)) {
    fail("max_normal_angle_degrees", "must be in (0, 90)");
  }
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Per-vertex and per-edge data of the start mesh: metric, reference normal (area-weighted
// mean of the incident input triangles), input triangle, curve and corner.
void initialise(remesh_ops::RemeshState& s, const TriangulatedMesh& start) {
  TriMesh& m = s.mesh;
  for (auto e : m.edges()) {
    remesh_ops::EdgeData& d = s.ed(e);
    d.flags = start.edge_flags[e.idx()] & (kEdgeBoundary | kEdgeSharp);
    d.curve = d.flags != 0 ? s.ref.curve_of_input_edge(e) : kNoCurve;
    if (d.curve == kNoCurve) d.flags = 0;  // a feature edge must belong to a curve
  }
  for (auto v : m.vertices()) {
    remesh_ops::VertexData& d = s.vd(v);
    const Eigen::Vector3d p = s.pos(v);
    d.tinv = s.tinv_at(p);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (auto f : m.vf_range(v)) {
      auto it = m.cfv_iter(f);
      const Eigen::Vector3d a = s.pos(*it), b = s.pos(*++it), c = s.pos(*++it);
      n += (b - a).cross(c - a);
      if (d.triangle == kNoTriangle) d.triangle = static_cast<std::uint32_t>(f.idx());
    }
    d.normal = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
    d.corner = (start.vertex_flags[v.idx()] & kVertexCorner) != 0;
    d.curve = d.corner ? kNoCurve : s.ref.curve_of_input_vertex(v);
    if (d.curve != kNoCurve) {
      const CurveProjection c = s.ref.project_to_curve(d.curve, p);
      d.segment = c.segment;
      // On a crease, the bisector of the two sides' normals: the area-weighted mean leans to
      // the side with the larger triangles, and on a crease sharper than 90° the other side's
      // triangles would then face away from it.
      if (c.triangle != kNoTriangle && c.other_triangle != kNoTriangle) {
        const Eigen::Vector3d b =
            s.triangle_normals[c.triangle] + s.triangle_normals[c.other_triangle];
        if (b.norm() > 1e-6) d.normal = b.normalized();
      }
    }
    // A feature vertex the curves do not know (should not happen) is held fixed.
    bool on_feature = false;
    for (auto e : m.ve_range(v)) on_feature |= s.ed(e).flags != 0;
    if (on_feature && d.curve == kNoCurve) d.corner = true;
  }
}

}  // namespace

RemeshResult remesh(const TriangulatedMesh& start, const ReferenceGeometry& reference,
                    const ControlSpace& cs, const RemeshParameters& params,
                    const std::function<bool(double)>& progress) {
  return remesh(TriangulatedMesh(start), reference, cs, params, progress);
}

RemeshResult remesh(TriangulatedMesh&& start, const ReferenceGeometry& reference,
                    const ControlSpace& cs, const RemeshParameters& params,
                    const std::function<bool(double)>& progress) {
  params.validate();
  if (start.edge_flags.size() != start.mesh.n_edges() ||
      start.vertex_flags.size() != start.mesh.n_vertices() ||
      start.mesh.n_faces() != reference.triangle_count()) {
    throw std::invalid_argument("remesh: start mesh does not match its flags or reference");
  }
  remesh_ops::RemeshState s(start.mesh, reference, cs, params);
  initialise(s, start);
  RemeshStats stats;
  auto report = [&](double fraction) {
    if (progress && !progress(fraction)) throw RemeshCancelled();
  };
  report(0.0);
  remesh_ops::LoopConvergence convergence;
  for (int pass = 0; pass < params.max_passes; ++pass) {
    // A report after every operator, not only every pass, so that a cancelled call or a passed
    // deadline stops within one operator's sweep even on large meshes.
    auto within_pass = [&](double share) { report((pass + share) / params.max_passes); };
    auto t0 = Clock::now();
    const std::size_t splits = remesh_ops::split_long_edges(s);
    stats.seconds_split += seconds_since(t0);
    within_pass(0.2);
    t0 = Clock::now();
    const std::size_t collapses = remesh_ops::collapse_short_edges(s);
    stats.seconds_collapse += seconds_since(t0);
    within_pass(0.4);
    t0 = Clock::now();
    stats.flips += remesh_ops::flip_edges(s);
    stats.seconds_flip += seconds_since(t0);
    within_pass(0.5);
    t0 = Clock::now();
    for (int k = 0; k < params.smoothing_steps; ++k) {
      stats.smoothing_moves += remesh_ops::smooth_vertices(s);
      within_pass(0.5 + 0.4 * (k + 1) / params.smoothing_steps);
    }
    stats.seconds_smooth += seconds_since(t0);
    t0 = Clock::now();
    stats.flips += remesh_ops::flip_edges(s);
    stats.seconds_flip += seconds_since(t0);
    s.compact();
    stats.splits += splits;
    stats.collapses += collapses;
    ++stats.passes;
    report(static_cast<double>(pass + 1) / params.max_passes);
    // Converged, or only oscillating where the metric varies fast (loop_convergence.hpp).
    if (convergence.done_after(splits + collapses, s.mesh.n_edges())) break;
  }

  // Input bumps and rims the output passes farther than the tolerance are split towards, the
  // few triangles the loop's rules leave far below the α aim are cleaned, and the refinement
  // runs again for what the cleanup's collapses and moves undid (they are guarded from the
  // output's side only), now keeping the cleanup's α target (docs/remeshing.md).
  remesh_ops::refine_far_input(s, 0.0);
  remesh_ops::clean_low_quality(s);
  remesh_ops::refine_far_input(s, remesh_ops::kCleanupTarget);

  RemeshResult r;
  s.compact();
  TriMesh& m = s.mesh;
  r.edge_flags.resize(m.n_edges());
  for (auto e : m.edges()) r.edge_flags[e.idx()] = s.ed(e).flags;
  r.vertex_flags.resize(m.n_vertices());
  for (auto v : m.vertices()) {
    const auto& d = s.vd(v);
    std::uint8_t f = 0;
    if (d.corner) f |= kVertexCorner | kVertexBoundary;
    if (d.curve != kNoCurve) f |= kVertexBoundary;
    r.vertex_flags[v.idx()] = f;
  }
  m.remove_property(s.vdata);
  m.remove_property(s.edata);
  s.stamps.remove_properties();
  m.update_face_normals();
  r.mesh = std::move(m);
  r.stats = stats;
  report(1.0);
  return r;
}

}  // namespace acsmesh
