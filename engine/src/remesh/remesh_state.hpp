#pragma once
// Internal state of one remeshing run, shared by the operators (split, collapse, flip,
// smoothing): the mesh being edited, per-vertex metric and reference data, per-edge feature
// data, and the geometric tests every operator applies before it changes the mesh.

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "acsmesh/control_space.hpp"
#include "acsmesh/mesh_types.hpp"
#include "acsmesh/reference_geometry.hpp"
#include "acsmesh/remesher.hpp"
#include "acsmesh/triangle_bvh.hpp"
#include "mesh/stable_compaction.hpp"
#include "remesh/change_stamps.hpp"
#include "remesh/packed_symmetric_matrix.hpp"

namespace acsmesh::remesh_ops {

// Distance from q to segment a-b (to a when the segment has no length).
inline double distance_to_segment(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((q - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - q).norm();
}

// Where the Hausdorff guard checks a chord, as fractions of it from one end; the midpoint is
// walked first.
inline constexpr std::array<double, 3> kChordGuardFractions = {0.25, 0.5, 0.75};

// 56 bytes (bunny_loop2 starts the remesh with 557 k vertices): T⁻¹ and the normal in float.
struct VertexData {
  PackedSymmetricMatrix3 tinv;  // T⁻¹ of the metric at the vertex
  // Reference normal (unit), in float: it only signs orientations and spans tangent planes.
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  std::uint32_t triangle = kNoTriangle;  // input triangle under the vertex
  std::uint32_t curve = kNoCurve;        // feature curve (non-corner feature)
  std::uint32_t segment = kNoSegment;    // segment hint on that curve
  bool corner = false;                   // never moves, never removed

  Eigen::Vector3d unit_normal() const { return normal.cast<double>(); }
  void set_normal(const Eigen::Vector3d& n) { normal = n.cast<float>(); }
};
static_assert(sizeof(VertexData) == 56);

struct EdgeData {
  std::uint8_t flags = 0;  // EdgeFlag bits (boundary / sharp)
  std::uint32_t curve = kNoCurve;
};

class RemeshState {
 public:
  // Edits `mesh` in place: OpenMesh meshes cannot be moved (std::move copies them), and on
  // bunny_loop2 each copy of the start mesh is ~100 MB.
  RemeshState(TriMesh& mesh, const ReferenceGeometry& reference, const ControlSpace& cs,
              const RemeshParameters& p);

  TriMesh& mesh;
  const ReferenceGeometry& ref;
  const ControlSpace& cs;
  const RemeshParameters& p;
  double cos_max_normal_angle;
  double feature_chord_tolerance;  // absolute, see RemeshParameters
  // Set by the cleanup only: triangle_ok judges a folded input facet by the surface around it.
  bool folded_facets_tolerated = false;
  // Large collapse queues and flip sweeps are judged ahead in parallel batches
  // (edge_collapse.cpp, edge_flip.cpp); false judges every edge in turn, with the same result
  // (tests compare the two).
  bool judge_ahead = true;
  // RemeshParameters::collapse_region_vertices; tests set smaller regions on small meshes.
  std::size_t collapse_region_vertices = p.collapse_region_vertices;
  std::span<const Eigen::Vector3d> input_points;  // ref.input_points(): curve chains index it
  const TriangleBvh& input_triangles;             // ref.input_triangles(), for facet normals
  OpenMesh::VPropHandleT<VertexData> vdata;
  OpenMesh::EPropHandleT<EdgeData> edata;
  // When each vertex last changed and where smoothing and flips failed (change_stamps.hpp);
  // every change in the loop must be stamped here.
  ChangeStamps stamps{mesh};

  // n · the area normal of input triangle t, inline for triangle_ok's inner loop: its sign is
  // the side of t that n points to (zero for a degenerate t). Only signs are asked for, so the
  // normal is not normalised (that was 11 % of the collapse sweep on bunny_loop2).
  double dot_input_facet(const Eigen::Vector3d& n, std::uint32_t t) const {
    const auto& c = input_triangles.triangle(t);
    const Eigen::Vector3d& a = input_points[c[0]];
    return n.dot((input_points[c[1]] - a).cross(input_points[c[2]] - a));
  }

  VertexData& vd(OpenMesh::VertexHandle v) { return mesh.property(vdata, v); }
  const VertexData& vd(OpenMesh::VertexHandle v) const { return mesh.property(vdata, v); }
  EdgeData& ed(OpenMesh::EdgeHandle e) { return mesh.property(edata, e); }
  const EdgeData& ed(OpenMesh::EdgeHandle e) const { return mesh.property(edata, e); }
  Eigen::Vector3d pos(OpenMesh::VertexHandle v) const { return to_eigen(mesh.point(v)); }

  bool is_feature(OpenMesh::EdgeHandle e) const { return ed(e).flags != 0; }
  // Feature vertex: on a curve or a corner (cannot move freely on the surface).
  bool is_feature(OpenMesh::VertexHandle v) const {
    return vd(v).corner || vd(v).curve != kNoCurve;
  }

  // Metric length of segment a-b given the ends' T⁻¹ (mean of the two end lengths).
  static double metric_length(const PackedSymmetricMatrix3& ta, const PackedSymmetricMatrix3& tb,
                              const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d e = b - a;
    return 0.5 * ((ta * e).norm() + (tb * e).norm());
  }
  // T⁻¹ of the metric at q, exactly symmetric.
  PackedSymmetricMatrix3 tinv_at(const Eigen::Vector3d& q) const;
  double edge_length(OpenMesh::EdgeHandle e) const;
  // Metric quality α = 4√3·A/Σℓ² with the mean T⁻¹ of the corners; signed by the reference
  // normal (negative when the triangle faces against it).
  static double alpha(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Matrix3d& tmean, const Eigen::Vector3d& ref_normal);
  // Whether triangle (a,b,c) with these corner data is non-degenerate and within the normal
  // angle of its reference normal; returns its α in `quality` (−1 when rejected).
  bool triangle_ok(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const VertexData& da, const VertexData& db, const VertexData& dc,
                   double& quality) const;
  double face_alpha(OpenMesh::FaceHandle f) const;
  // Whether a feature edge a-b on `curve` stays within the chord tolerance of the curve's input
  // chain between the two ends (da/db give segment hints for ends on that curve).
  bool feature_chord_ok(std::uint32_t curve, const Eigen::Vector3d& a, const VertexData& da,
                        const Eigen::Vector3d& b, const VertexData& db) const;
  // Whether p is within the Hausdorff tolerance of the input (always true without one).
  bool near_input(const Eigen::Vector3d& p, std::uint32_t hint) const;
  // Whether segment a-b is within the Hausdorff tolerance of the input at its midpoint and its
  // quarter points: a chord that cuts a crease of the input (one not sharp enough to be a
  // feature) is farthest from it near the crease, not at its midpoint.
  bool chord_near_input(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        std::uint32_t hint) const;
  // The same, and `bounds` receives upper bounds of those points' distances from the input (by
  // kChordGuardFractions from a). With `known` bounds for the chord before a moved by `a_moved`,
  // a point whose known bound grown by its own move, (1 − t)·a_moved, is within the tolerance
  // is not walked: the distance from a set is 1-Lipschitz (smoothing, chord_bound_cache.hpp).
  bool chord_near_input(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::uint32_t hint,
                        const std::array<double, 3>* known, double a_moved,
                        std::array<double, 3>& bounds) const;
  // Whether chord q-x, replacing chord r-x of the surface (r: the point q was placed for), is
  // at each guard point within the tolerance or no farther from the input than r-x's point
  // (q-x's distances from a local search, r-x's from the global one; for the few refinement
  // splits that fail chord_near_input).
  bool chord_no_farther_than_replaced(const Eigen::Vector3d& q, const Eigen::Vector3d& r,
                                      const Eigen::Vector3d& x, std::uint32_t hint) const;
  // Vertex data for a point placed on the reference (metric looked up at the point).
  VertexData make_vertex_data(const Eigen::Vector3d& p, const Eigen::Vector3d& normal,
                              std::uint32_t triangle, std::uint32_t curve,
                              std::uint32_t segment) const;
  // Compacts the mesh (handles change; properties follow, the survivors keep their order:
  // stable_compaction.hpp) when something was deleted since the last time: a compaction walks
  // every element even when there is nothing to remove (2 ms on camelhead's output, in 7 of the
  // 12 calls; the far-input rounds only split).
  void compact() {
    if (!deleted_since_compact) return;
    compact_stably(mesh);
    deleted_since_compact = false;
  }
  // Set by whatever deletes elements (collapse_edge); true at first, for a mesh that arrives
  // with deleted elements.
  bool deleted_since_compact = true;
};

// Visits v's faces as they would be with v moved to q: on_face(f, α) for each face that stays
// valid against the reference; false at the first that does not. Shared by smoothing and the
// low-quality cleanup, which try vertex moves the same way.
template <class OnFace>
bool for_each_moved_face(const RemeshState& s, OpenMesh::VertexHandle v, const Eigen::Vector3d& q,
                         const VertexData& dq, OnFace&& on_face) {
  for (auto f : s.mesh.vf_range(v)) {
    std::array<Eigen::Vector3d, 3> ps;
    std::array<const VertexData*, 3> ds;
    int k = 0;
    for (auto w : s.mesh.fv_range(f)) {
      ps[k] = w == v ? q : s.pos(w);
      ds[k] = w == v ? &dq : &s.vd(w);
      ++k;
    }
    double a;
    if (!s.triangle_ok(ps[0], ps[1], ps[2], *ds[0], *ds[1], *ds[2], a)) return false;
    on_face(f, a);
  }
  return true;
}

// Per-vertex and per-edge data of the start mesh (remesh_loop.cpp): metric, reference normal,
// input triangle, curve and corner. `start` is the mesh s edits, with its flags.
void initialise_from_start(RemeshState& s, const TriangulatedMesh& start);

std::size_t split_long_edges(RemeshState& s);
std::size_t collapse_short_edges(RemeshState& s);
std::size_t flip_edges(RemeshState& s);
class ChordBoundCache;
// One smoothing step. With a cache (chord_bound_cache.hpp, begun before a pass's first step),
// the Hausdorff guard's walks are skipped for points that provably stay within the tolerance.
std::size_t smooth_vertices(RemeshState& s, ChordBoundCache* chord_bounds = nullptr);
// After the loop: triangles below the α aim are flipped, collapsed or have a vertex moved,
// worst first, when the worst α around them rises (low_quality_cleanup.cpp).
std::size_t clean_low_quality(RemeshState& s);
// The α the cleanup lifts triangles to: above the 0.2 aim, since the quality report measures α
// a little differently (metric at the centroid).
inline constexpr double kCleanupTarget = 0.25;
// With a Hausdorff tolerance, after the loop: splits output edges next to input vertices that
// lie farther than the tolerance from the output, making no triangle under min_alpha
// (far_input_refinement.cpp).
// With a record, a run after the recorded one measures only the input vertices whose nearness
// may have changed since (far_input_refinement.cpp), and each run records its first round.
// A triangle by its corners' coordinates, corners in lexicographic order: the same triangle
// whatever its handle, its corners' order or the mesh's compactions.
using TriangleKey = std::array<double, 9>;
struct FarInputRecord {
  std::vector<TriangleKey> measured;  // the output's triangles then, sorted
  std::vector<std::uint32_t> far;     // the input vertices far then
  bool valid = false;
};
std::size_t refine_far_input(RemeshState& s, double min_alpha, FarInputRecord* record = nullptr);

// Where v lands when moved towards `target`: projected onto its curve, or within its tangent
// plane and then onto the surface, with the vertex data there; false when the result is not
// finite or v would not move. Shared by smoothing and the cleanup's vertex moves.
bool place_moved_vertex(const RemeshState& s, OpenMesh::VertexHandle v,
                        const Eigen::Vector3d& target, Eigen::Vector3d& q, VertexData& dq);

// Split steps shared by split_long_edges and the cleanup (edge_split.cpp).
// Places the new vertex of edge e: on the edge's curve for a feature edge, else on the surface.
bool place_split_vertex(const RemeshState& s, OpenMesh::EdgeHandle e, Eigen::Vector3d& q,
                        VertexData& d);
// How a split's new chords (both halves of the edge and those to the opposite vertices) are
// guarded. The loop keeps them within the tolerance. The far-input refinement also takes a
// chord no farther from the input than the part of the face it replaces: where the output
// spans a ridge or a groove of the input, every chord from the new vertex to an opposite
// corner can stay beyond the tolerance, and the strict guard then left the input there far.
enum class SplitChordGuard { kWithinTolerance, kNoFartherThanReplaced };
// Whether splitting e at q keeps the triangles it makes valid against the reference, near the
// input (q itself, and the new chords as `guard` says) and no sliver worse than both the
// quality floor and the face they split; the worst α of those triangles goes to worst_alpha
// when given.
bool split_keeps_validity(const RemeshState& s, OpenMesh::EdgeHandle e, const Eigen::Vector3d& q,
                          const VertexData& dq, double* worst_alpha = nullptr,
                          SplitChordGuard guard = SplitChordGuard::kWithinTolerance);
// Splits e at q, the two halves keeping e's feature data.
void split_edge(RemeshState& s, OpenMesh::EdgeHandle e, const Eigen::Vector3d& q,
                const VertexData& dq);

// Collapse checks shared by collapse_short_edges and the cleanup (edge_collapse.cpp).
// Whether removing from_vertex(h) into to_vertex(h) respects the features.
bool collapse_features_allow(const RemeshState& s, OpenMesh::HalfedgeHandle h);
// The link condition (collapse_keeps_manifold, OpenMesh's rules), and no two triangles left back
// to back (closed tetrahedron, or a valence-3 vertex next to the edge on both sides), which
// the link condition accepts.
bool collapse_topology_allows(const RemeshState& s, OpenMesh::HalfedgeHandle h);
// The worst α of the triangles once from_vertex(h) is moved to to_vertex(h)'s place, or −1 when
// a guard fails; a new edge may be at most length_scale × the split length.
double collapse_quality(const RemeshState& s, OpenMesh::HalfedgeHandle h,
                        double length_scale = 1.0);
// Its two halves: the length and triangle tests (the α, or −1), and the Hausdorff and curve
// chord guards on the new edges (the costly walks).
double collapse_shape_quality(const RemeshState& s, OpenMesh::HalfedgeHandle h,
                              double length_scale = 1.0);
bool collapse_stays_near_input(const RemeshState& s, OpenMesh::HalfedgeHandle h);
// The metric length under which the sweep collapses e (the boundary one for a feature edge).
double collapse_threshold(const RemeshState& s, OpenMesh::EdgeHandle e);
// The halfedge to collapse e by when e is shorter than below_length, invalid for none: the side
// with the better α among those that pass every test (side 0 on a tie).
OpenMesh::HalfedgeHandle choose_collapse(const RemeshState& s, OpenMesh::EdgeHandle e,
                                         double below_length);
// Collapses h, keeping the feature data of the edges that merge.
void collapse_edge(RemeshState& s, OpenMesh::HalfedgeHandle h);
// The same without the clock's tick and the compaction flag, the state every collapse shares:
// it writes only the elements around h's ends (collapse_within_regions runs it in parallel).
void collapse_edge_in_place(RemeshState& s, OpenMesh::HalfedgeHandle h);
// The collapse sweep's first part on a mesh of many regions (collapse_within_regions.cpp): the
// short edges deep inside each region, shortest first within it, the regions in parallel. The
// sweep then takes every short edge left, across the regions' borders too.
std::size_t collapse_within_regions(RemeshState& s);
// After each collapse sweep: a feature curve left with more edges than its metric length
// rounds to (at least one, three when closed) loses its shortest edges under unit length, each
// collapse guarded as in the sweep (feature_curve_thinning.cpp).
std::size_t thin_feature_curves(RemeshState& s);

}  // namespace acsmesh::remesh_ops
