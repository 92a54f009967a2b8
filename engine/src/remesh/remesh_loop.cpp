// The remeshing loop: split, collapse, flip, smooth, repeated until (almost) no split or
// collapse is left, they stall, or the pass limit is reached; the mesh is compacted once per pass.

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "acsmesh/input_error.hpp"
#include "acsmesh/polygon_triangulation.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/remesher.hpp"
#include "mesh/free_heap_pages.hpp"
#include "remesh/chord_bound_cache.hpp"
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
  if (first_pass_smoothing_steps < 0 || first_pass_smoothing_steps > 100) {
    fail("first_pass_smoothing_steps", "must be in [0, 100]");
  }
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
constexpr int kInitGrain = 1024;  // vertices or edges per parallel task of the initialisation
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The area-weighted mean normal of the start mesh's triangles reached from `seed` (one of v's
// faces) across non-feature edges that have a corner within `radius` of v: the surface of one
// sector between v's feature edges as far as the remesh's triangles at v will reach. `mark`
// holds per face the key of the last search that visited it (distinct for every search).
Eigen::Vector3d sector_normal(const remesh_ops::RemeshState& s, OpenMesh::VertexHandle v,
                              OpenMesh::FaceHandle seed, double radius, int key,
                              OpenMesh::EdgeHandle barrier, std::vector<int>& mark,
                              std::vector<OpenMesh::FaceHandle>& queue) {
  constexpr std::size_t kMaxFaces = 256;  // bounds the search on start meshes finer than that
  const TriMesh& m = s.mesh;
  const Eigen::Vector3d p = s.pos(v);
  const double r2 = radius * radius;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  queue.assign(1, seed);
  mark[seed.idx()] = key;
  for (std::size_t i = 0; i < queue.size() && i < kMaxFaces; ++i) {
    const OpenMesh::FaceHandle f = queue[i];
    auto it = m.cfv_iter(f);
    const Eigen::Vector3d a = s.pos(*it), b = s.pos(*++it), c = s.pos(*++it);
    sum += (b - a).cross(c - a);
    for (auto h : m.fh_range(f)) {
      if (s.ed(m.edge_handle(h)).flags != 0 || m.edge_handle(h) == barrier) continue;
      const auto o = m.opposite_face_handle(h);
      if (!o.is_valid() || mark[o.idx()] == key) continue;
      bool near = false;
      for (auto w : m.fv_range(o)) near |= (s.pos(w) - p).squaredNorm() <= r2;
      if (!near) continue;
      mark[o.idx()] = key;
      queue.push_back(o);
    }
  }
  return sum;
}

// The reference normal of an interior feature vertex (a crease or corner vertex, no boundary
// edge): the sum of the unit normals of the sectors its feature edges cut its fan into, each
// the surface within the shortest metric unit around v (sector_normal). Neither sector may
// dominate: the area-weighted mean leans to the side with the larger triangles, and on a
// crease sharper than 90° the other side's triangles then face away from it. Nor may the
// triangle next to the curve stand for a sector: a sliver bevel 1e-4 wide along a crease
// (camelhead's mouth) turns 60° from the sheet beyond it, which the remesh's triangles at v
// follow. False (normal unchanged) for fewer than two sectors or a boundary edge.
bool feature_vertex_normal(const remesh_ops::RemeshState& s, OpenMesh::VertexHandle v,
                           int& next_key, std::vector<int>& mark,
                           std::vector<OpenMesh::FaceHandle>& queue, Eigen::Vector3d& normal) {
  const TriMesh& m = s.mesh;
  if (m.is_boundary(v)) return false;
  // Frobenius norm: at most the shortest unit.
  const double radius = 1.0 / s.vd(v).tinv.full().norm();
  std::vector<OpenMesh::HalfedgeHandle> cuts;  // one per sector: face(h) is its first face
  for (auto h : m.voh_range(v)) {
    if (s.ed(m.edge_handle(h)).flags != 0) cuts.push_back(h);
  }
  // A chain end: the crease may go on where preprocessing found no sharp edge (camelhead's
  // neck corners, where a parallel chain was dropped), so the fan is cut also at the edge that
  // continues the chain, when one turns from it by less than 60°. On a crease that fades out
  // the two sides agree and the sum is the mean.
  OpenMesh::EdgeHandle barrier;
  if (cuts.size() == 1) {
    const Eigen::Vector3d p = s.pos(v);
    const Eigen::Vector3d along = (p - s.pos(m.to_vertex_handle(cuts[0]))).normalized();
    double best = std::cos(60.0 * M_PI / 180.0);
    OpenMesh::HalfedgeHandle next;
    for (auto h : m.voh_range(v)) {
      const double c = (s.pos(m.to_vertex_handle(h)) - p).normalized().dot(along);
      if (h != cuts[0] && c > best) {
        best = c;
        next = h;
      }
    }
    if (!next.is_valid()) return false;
    barrier = m.edge_handle(next);
    cuts.push_back(next);
  }
  if (cuts.size() < 2) return false;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (auto h : cuts) {
    // face(h) lies after edge(h) in the ring: one seed per sector.
    const Eigen::Vector3d n =
        sector_normal(s, v, m.face_handle(h), radius, next_key++, barrier, mark, queue);
    if (!(n.norm() > 0)) return false;
    sum += n.normalized();
  }
  if (!(sum.norm() > 1e-6)) return false;
  normal = sum.normalized();
  return true;
}

}  // namespace

// The reference normal is the area-weighted mean of the incident input triangles, the
// sectors' sum at a feature vertex.
void remesh_ops::initialise_from_start(remesh_ops::RemeshState& s, const TriangulatedMesh& start) {
  TriMesh& m = s.mesh;
  // Edges, then vertices, each from its own data and the reference alone: in parallel (on
  // bunny_loop2 this was 0.27 s in one thread, most of it the metric at every vertex).
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(m.n_edges()), kInitGrain),
                    [&](const tbb::blocked_range<int>& r) {
                      for (int i = r.begin(); i != r.end(); ++i) {
                        const OpenMesh::EdgeHandle e(i);
                        remesh_ops::EdgeData& d = s.ed(e);
                        d.flags = start.edge_flags[i] & (kEdgeBoundary | kEdgeSharp);
                        d.curve = d.flags != 0 ? s.ref.curve_of_input_edge(e) : kNoCurve;
                        // A feature edge must belong to a curve.
                        if (d.curve == kNoCurve) d.flags = 0;
                      }
                    });
  // A feature vertex the curves do not know (should not happen) is held fixed, after its
  // normal is found as for the vertex it was.
  std::vector<char> held(m.n_vertices(), 0);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, static_cast<int>(m.n_vertices()), kInitGrain),
      [&](const tbb::blocked_range<int>& r) {
        for (int i = r.begin(); i != r.end(); ++i) {
          const OpenMesh::VertexHandle v(i);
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
          d.set_normal(n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ());
          d.corner = (start.vertex_flags[i] & kVertexCorner) != 0;
          d.curve = d.corner ? kNoCurve : s.ref.curve_of_input_vertex(v);
          if (d.curve != kNoCurve) d.segment = s.ref.project_to_curve(d.curve, p).segment;
          bool on_feature = false;
          for (auto e : m.ve_range(v)) on_feature |= s.ed(e).flags != 0;
          held[i] = on_feature && d.curve == kNoCurve;
        }
      });
  // Crease and corner vertices: the sectors' normals, not the mean (feature_vertex_normal).
  // Its searches share scratch, so in turn; they are few.
  std::vector<int> mark(m.n_faces(), -1);
  std::vector<OpenMesh::FaceHandle> queue;
  int next_key = 0;
  for (auto v : m.vertices()) {
    remesh_ops::VertexData& d = s.vd(v);
    if (d.corner || d.curve != kNoCurve) {
      Eigen::Vector3d fn;
      if (feature_vertex_normal(s, v, next_key, mark, queue, fn)) d.set_normal(fn);
    }
    if (held[v.idx()]) d.corner = true;
  }
}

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
  remesh_ops::initialise_from_start(s, start);
  // Its scratch (a mark per face) is freed where the state's arrays cannot reuse it.
  release_free_heap_pages();
  // The state holds the flags from here on (2.2 MB on bunny_loop2, through the memory peak).
  std::vector<std::uint8_t>().swap(start.edge_flags);
  std::vector<std::uint8_t>().swap(start.vertex_flags);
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
    const std::size_t collapses =
        remesh_ops::collapse_short_edges(s) + remesh_ops::thin_feature_curves(s);
    stats.seconds_collapse += seconds_since(t0);
    // Compacted before the flips: they and the smoothing size their arrays by the mesh's
    // element counts, which after bunny_loop2's first collapses are 95 % deleted elements
    // (those arrays were the remesh's memory peak, 284 -> 275 MB, and cost 0.09 s). The
    // collapses' queues and regions are handed back first, before anything is allocated again
    // (OpenMesh's garbage_collection, used before compact_stably, put 18 MB of handle maps on
    // top of them).
    if (s.deleted_since_compact) release_free_heap_pages();
    s.compact();
    within_pass(0.4);
    t0 = Clock::now();
    stats.flips += remesh_ops::flip_edges(s);
    stats.seconds_flip += seconds_since(t0);
    within_pass(0.5);
    t0 = Clock::now();
    // Guard point bounds carry over between the steps (vertices only move in between).
    remesh_ops::ChordBoundCache chord_bounds;
    if (params.hausdorff_tolerance > 0) chord_bounds.begin(s.mesh);
    const int steps = pass == 0 ? params.first_pass_smoothing_steps : params.smoothing_steps;
    for (int k = 0; k < steps; ++k) {
      stats.smoothing_moves += remesh_ops::smooth_vertices(s, &chord_bounds);
      within_pass(0.5 + 0.4 * (k + 1) / steps);
    }
    chord_bounds.end();
    stats.seconds_smooth += seconds_since(t0);
    // No flip sweep after smoothing (the paper's order): the next pass flips after its
    // collapses, and the last pass's moves are followed by the cleanup (docs/remeshing.md).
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
  // The record (far_input_refinement.cpp) costs about as much per output triangle as the
  // second run's measuring does per input vertex: it pays on a fine input (bunny_loop2 at
  // --hausdorff 1e-3, 557 k vertices for 36 k triangles: that run 0.19 -> 0.03 s), not on
  // camelhead (11 k for 18 k: both runs 2 ms slower).
  remesh_ops::FarInputRecord far_input;
  remesh_ops::FarInputRecord* record =
      s.input_points.size() >= 4 * s.mesh.n_faces() ? &far_input : nullptr;
  remesh_ops::refine_far_input(s, 0.0, record);
  remesh_ops::clean_low_quality(s);
  remesh_ops::refine_far_input(s, remesh_ops::kCleanupTarget, record);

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
  if (!m.has_face_normals()) m.request_face_normals();
  m.update_face_normals();
  r.mesh = std::move(m);
  r.stats = stats;
  report(1.0);
  return r;
}

}  // namespace acsmesh
