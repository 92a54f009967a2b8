// Far-input refinement, run after the loop when a Hausdorff tolerance is set. The loop's guard
// keeps the output near the input (its vertices and points along its edges), not the input near
// the output: a bump or a thin rim of the input between output vertices can stay farther than the
// tolerance (bunny at `--hausdorff 1e-3` was 0.143 % D from its output for a 0.1 % request).
// Each round measures every input vertex against the output triangles and, farthest first,
// splits the edge of the output triangle nearest to it that passes closest to it, or the next
// one: the first whose split passes the loop's split tests and makes no triangle under
// min_alpha. The new vertex is the edge's midpoint on the reference, as in the loop (placing it
// at the input vertex itself did worse on bunny: 0.126 % D against 0.099 %), except for a
// vertex that stalled: one a previous round's split did not bring nearer, such as a spike of
// scan noise narrower than the patches, whose reference smooths it away. Its split goes to the
// input vertex itself when that split is valid (bunny at 2e-3: 0.246 → 0.200 % D). A face is
// split once a round; rounds repeat while a split was made, at most kRounds times. Sequential in
// that order, so the result does not depend on threads (distances are measured in parallel).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "acsmesh/triangle_bvh.hpp"
#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

namespace {

constexpr int kRounds = 4;
// A far vertex whose distance fell by less than this share since the previous round stalled.
constexpr double kStalled = 0.9;

struct FarPoint {
  double distance;
  std::uint32_t input_vertex;
  std::uint32_t face;  // nearest output face
};

// Input vertices farther than the tolerance from the output, farthest first, among
// `candidates` (empty: all of them).
std::vector<FarPoint> far_input_vertices(const RemeshState& s, double tolerance,
                                         const std::vector<std::uint32_t>& candidates) {
  const TriangleBvh bvh(s.mesh);
  const auto points = s.ref.input_points();
  const std::size_t n = candidates.empty() ? points.size() : candidates.size();
  std::vector<FarPoint> hit(n, FarPoint{0.0, 0, 0});
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
          const std::uint32_t i =
              candidates.empty() ? static_cast<std::uint32_t>(k) : candidates[k];
          SurfacePoint sp;
          // Only points beyond the tolerance matter: search outside it alone.
          if (bvh.closest_point_within(points[i], tolerance * tolerance, sp)) {
            continue;
          }
          const SurfacePoint far = bvh.closest_point(points[i]);
          hit[k] = FarPoint{std::sqrt(far.squared_distance), i, bvh.source_face(far.triangle)};
        }
      });
  std::vector<FarPoint> far;
  for (const FarPoint& f : hit) {
    if (f.distance > tolerance) far.push_back(f);
  }
  std::sort(far.begin(), far.end(), [](const FarPoint& x, const FarPoint& y) {
    return x.distance != y.distance ? x.distance > y.distance : x.input_vertex < y.input_vertex;
  });
  return far;
}

// The split vertex of e at the input vertex p itself, for a far vertex that a round's split at
// the edge's midpoint did not bring nearer: a bump narrower than the patch fits (scan noise)
// is smoothed away by the reference, so no midpoint on it comes closer.
bool place_at_input_vertex(const RemeshState& s, OpenMesh::EdgeHandle e, const Eigen::Vector3d& p,
                           Eigen::Vector3d& q, VertexData& dq) {
  const auto a = s.mesh.from_vertex_handle(s.mesh.halfedge_handle(e, 0));
  const SurfaceProjection on_input = s.ref.closest_on_input(p, s.vd(a).triangle);
  q = on_input.point;
  dq = s.make_vertex_data(q, on_input.normal, on_input.triangle, kNoCurve, kNoSegment);
  return q.allFinite();
}

}  // namespace

std::size_t refine_far_input(RemeshState& s, double min_alpha) {
  const double tolerance = s.p.hausdorff_tolerance;
  if (!(tolerance > 0)) return 0;
  TriMesh& m = s.mesh;
  std::size_t splits = 0;
  // Each input vertex's distance in the previous round (infinity: not far then).
  std::vector<double> previous(s.ref.input_points().size(),
                               std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> candidates;  // empty: every input vertex
  for (int round = 0; round < kRounds; ++round) {
    s.compact();  // the BVH indexes faces by handle: no deleted ones
    // After the first round only the vertices still far then are measured again: a round's
    // splits bring the surface nearer to the input, and measuring all of them each round was
    // ~9 % of bunny's pipeline.
    const std::vector<FarPoint> far = far_input_vertices(s, tolerance, candidates);
    if (far.empty()) break;
    candidates.clear();
    for (const FarPoint& f : far) candidates.push_back(f.input_vertex);
    std::vector<char> stalled(far.size(), 0);
    for (std::size_t i = 0; i < far.size(); ++i) {
      stalled[i] = far[i].distance > kStalled * previous[far[i].input_vertex];
    }
    std::fill(previous.begin(), previous.end(), std::numeric_limits<double>::infinity());
    for (const FarPoint& f : far) previous[f.input_vertex] = f.distance;
    if (s.p.max_vertices > 0 && m.n_vertices() + far.size() > s.p.max_vertices) break;
    std::vector<char> touched(m.n_faces(), 0);
    std::size_t round_splits = 0;
    for (std::size_t i = 0; i < far.size(); ++i) {
      const FarPoint& f = far[i];
      const OpenMesh::FaceHandle face(static_cast<int>(f.face));
      if (touched[f.face]) continue;
      const Eigen::Vector3d& p = s.ref.input_points()[f.input_vertex];
      std::array<std::pair<double, OpenMesh::EdgeHandle>, 3> edges;
      int k = 0;
      for (auto h : m.fh_range(face)) {
        const double d =
            distance_to_segment(p, s.pos(m.from_vertex_handle(h)), s.pos(m.to_vertex_handle(h)));
        edges[k++] = {d, m.edge_handle(h)};
      }
      std::sort(edges.begin(), edges.end(), [](const auto& x, const auto& y) {
        return x.first != y.first ? x.first < y.first : x.second.idx() < y.second.idx();
      });
      for (const auto& candidate : edges) {
        const OpenMesh::EdgeHandle e = candidate.second;  // a lambda below captures it
        // Its other face is split too: it must not have been split already this round.
        bool free = true;
        for (int side = 0; side < 2; ++side) {
          const auto g = m.face_handle(m.halfedge_handle(e, side));
          if (g.is_valid() &&
              (static_cast<std::size_t>(g.idx()) >= touched.size() || touched[g.idx()])) {
            free = false;
          }
        }
        if (!free) continue;
        // A stalled vertex's split is tried at the vertex first, then at the midpoint.
        auto splits_well = [&](bool at_input_vertex, Eigen::Vector3d& q, VertexData& dq) {
          double worst = 0.0;
          const bool placed = at_input_vertex ? place_at_input_vertex(s, e, p, q, dq)
                                              : place_split_vertex(s, e, q, dq);
          return placed && split_keeps_validity(s, e, q, dq, &worst) && worst >= min_alpha;
        };
        Eigen::Vector3d q;
        VertexData dq;
        const bool at_vertex = stalled[i] && !s.is_feature(e);
        if (!(at_vertex && splits_well(true, q, dq)) && !splits_well(false, q, dq)) continue;
        for (int side = 0; side < 2; ++side) {
          const auto g = m.face_handle(m.halfedge_handle(e, side));
          if (g.is_valid()) touched[g.idx()] = 1;
        }
        split_edge(s, e, q, dq);
        ++round_splits;
        break;
      }
    }
    splits += round_splits;
    if (round_splits == 0) break;
  }
  return splits;
}

}  // namespace acsmesh::remesh_ops
