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
//
// A run after another (after the cleanup) need not measure every input vertex again: one that
// was within the tolerance of a triangle still is while that triangle is in the output, so
// only the vertices far then and those within the tolerance of a triangle gone since are
// measured (FarInputRecord). The far ones found are the same as when measuring all.

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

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

// Exact distances from the output's triangles through one run's rounds: a BVH of the output as
// the run's first round found it, less the faces that differ from it since, and a small BVH of
// those faces as they are now (split, or added by splits), rebuilt every round. Rebuilding the
// whole BVH every round took 2.4 ms of camelhead's 18 k triangles to measure the few vertices
// still far. Answers are those of a BVH of the whole output: the same triangles, each the same
// corners in the same order, ties to the lowest face index.
class OutputDistances {
 public:
  // m must have no deleted faces, now or at any refresh (face handles stay as they are).
  explicit OutputDistances(const TriMesh& m) : base_(m) {
    base_triangle_of_face_.assign(m.n_faces(), kNone);
    for (std::size_t t = 0; t < base_.triangle_count(); ++t) {
      base_triangle_of_face_[base_.source_face(t)] = static_cast<std::uint32_t>(t);
    }
    base_ignored_.assign(base_.triangle_count(), 0);
  }

  // Brings the answers up to the mesh as it is now.
  void refresh(const TriMesh& m) {
    std::vector<Eigen::Vector3d> points;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    changed_face_.clear();
    for (auto f : m.faces()) {
      std::array<std::uint32_t, 3> corners{};
      int k = 0;
      for (auto v : m.fv_range(f)) corners[k++] = static_cast<std::uint32_t>(v.idx());
      const auto i = static_cast<std::size_t>(f.idx());
      const std::uint32_t t = i < base_triangle_of_face_.size() ? base_triangle_of_face_[i] : kNone;
      const bool same = t != kNone && same_as_base(m, t, corners);
      if (t != kNone) base_ignored_[t] = same ? 0 : 1;
      if (same) continue;
      const auto first = static_cast<std::uint32_t>(points.size());
      for (std::uint32_t c : corners)
        points.push_back(to_eigen(m.point(OpenMesh::VertexHandle(static_cast<int>(c)))));
      triangles.push_back({first, first + 1, first + 2});
      changed_face_.push_back(static_cast<std::uint32_t>(i));
    }
    changed_ = TriangleBvh(std::move(points), std::move(triangles));
  }

  bool any_within(const Eigen::Vector3d& p, double squared_radius) const {
    return base_.any_within(p, squared_radius, base_ignored_) ||
           changed_.any_within(p, squared_radius);
  }

  // The nearest face and the distance to it.
  std::pair<double, std::uint32_t> nearest(const Eigen::Vector3d& p) const {
    constexpr double kAll = std::numeric_limits<double>::infinity();
    std::pair<double, std::uint32_t> best{kAll, kNone};
    SurfacePoint sp;
    if (base_.closest_point_within(p, kAll, sp, base_ignored_)) {
      best = {sp.squared_distance, base_.source_face(sp.triangle)};
    }
    if (changed_.closest_point_within(p, kAll, sp)) {
      const std::pair<double, std::uint32_t> c{sp.squared_distance, changed_face_[sp.triangle]};
      if (c < best) best = c;
    }
    return {std::sqrt(best.first), best.second};
  }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  bool same_as_base(const TriMesh& m, std::uint32_t t,
                    const std::array<std::uint32_t, 3>& corners) const {
    if (base_.triangle(t) != corners) return false;
    for (std::uint32_t c : corners) {
      if (base_.point(c) != to_eigen(m.point(OpenMesh::VertexHandle(static_cast<int>(c))))) {
        return false;
      }
    }
    return true;
  }

  TriangleBvh base_;
  std::vector<std::uint32_t> base_triangle_of_face_;
  std::vector<std::uint8_t> base_ignored_;  // per base triangle: its face differs now
  TriangleBvh changed_;
  std::vector<std::uint32_t> changed_face_;  // face of each triangle of changed_
};

// Input vertices farther than the tolerance from the output, farthest first, among
// `candidates` (null: all of them).
std::vector<FarPoint> far_input_vertices(const RemeshState& s, const OutputDistances& output,
                                         double tolerance,
                                         const std::vector<std::uint32_t>* candidates) {
  const auto points = s.ref.input_points();
  const std::size_t n = candidates ? candidates->size() : points.size();
  // Each worker keeps the far ones it finds (a slot per input vertex was 9 MB on bunny_loop2,
  // at the remesh's memory peak); the sort below puts them in one order for any split of work.
  tbb::enumerable_thread_specific<std::vector<FarPoint>> found;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<FarPoint>& mine = found.local();
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
          const std::uint32_t i = candidates ? (*candidates)[k] : static_cast<std::uint32_t>(k);
          // Only points beyond the tolerance matter: one triangle within it settles the rest.
          if (output.any_within(points[i], tolerance * tolerance)) continue;
          const auto [distance, face] = output.nearest(points[i]);
          if (distance > tolerance) mine.push_back(FarPoint{distance, i, face});
        }
      });
  std::vector<FarPoint> far;
  for (const auto& mine : found) far.insert(far.end(), mine.begin(), mine.end());
  std::sort(far.begin(), far.end(), [](const FarPoint& x, const FarPoint& y) {
    return x.distance != y.distance ? x.distance > y.distance : x.input_vertex < y.input_vertex;
  });
  return far;
}

// The output's triangles as keys, sorted.
std::vector<TriangleKey> triangle_keys(const TriMesh& m) {
  std::vector<TriangleKey> keys;
  keys.reserve(m.n_faces());
  for (auto f : m.faces()) {
    std::array<std::array<double, 3>, 3> c;
    int k = 0;
    for (auto v : m.fv_range(f)) {
      const auto& p = m.point(v);
      c[k++] = {p[0], p[1], p[2]};
    }
    std::sort(c.begin(), c.end());
    keys.push_back(
        {c[0][0], c[0][1], c[0][2], c[1][0], c[1][1], c[1][2], c[2][0], c[2][1], c[2][2]});
  }
  tbb::parallel_sort(keys.begin(), keys.end());
  return keys;
}

// The input vertices to measure after the record's run: those far then, and those within the
// tolerance of a recorded triangle that is no longer in the output (their nearness may have
// gone with it). Ascending.
std::vector<std::uint32_t> vertices_to_remeasure(const RemeshState& s, double tolerance,
                                                 const FarInputRecord& record,
                                                 const std::vector<TriangleKey>& now) {
  std::vector<TriangleKey> gone;
  std::set_difference(record.measured.begin(), record.measured.end(), now.begin(), now.end(),
                      std::back_inserter(gone));
  std::vector<char> remeasure(s.ref.input_points().size(), 0);
  for (std::uint32_t v : record.far) remeasure[v] = 1;
  if (!gone.empty()) {
    std::vector<Eigen::Vector3d> points;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (const TriangleKey& k : gone) {
      const auto first = static_cast<std::uint32_t>(points.size());
      for (int c = 0; c < 3; ++c) points.emplace_back(k[3 * c], k[3 * c + 1], k[3 * c + 2]);
      triangles.push_back({first, first + 1, first + 2});
    }
    const TriangleBvh removed(std::move(points), std::move(triangles));
    // A hair over the tolerance: a vertex exactly at it from a removed triangle is taken too.
    const double radius = tolerance * (1 + 1e-9);
    const auto input = s.ref.input_points();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, input.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          if (removed.any_within(input[i], radius * radius)) remeasure[i] = 1;
                        }
                      });
  }
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < remeasure.size(); ++i) {
    if (remeasure[i]) out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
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

std::size_t refine_far_input(RemeshState& s, double min_alpha, FarInputRecord* record) {
  const double tolerance = s.p.hausdorff_tolerance;
  if (!(tolerance > 0)) return 0;
  TriMesh& m = s.mesh;
  std::size_t splits = 0;
  // The far input vertices of the previous round and their distances, by vertex (the others
  // were not far then): a distance per input vertex was 4.5 MB on bunny_loop2, at the remesh's
  // memory peak.
  std::vector<std::pair<std::uint32_t, double>> previous;
  std::vector<std::uint32_t> candidates;
  bool measure_all = true;
  std::optional<OutputDistances> output;
  for (int round = 0; round < kRounds; ++round) {
    // The BVHs index faces by handle: no deleted ones (the rounds only split, so this
    // compacts before the first at most).
    if (s.deleted_since_compact) {
      s.compact();
      output.reset();
    }
    if (output) {
      output->refresh(m);
    } else {
      output.emplace(m);
    }
    // After the first round only the vertices still far then are measured again: a round's
    // splits bring the surface nearer to the input, and measuring all of them each round was
    // ~9 % of bunny's pipeline.
    const bool first_round = round == 0;
    std::vector<TriangleKey> keys;
    if (first_round && record) {
      keys = triangle_keys(m);
      if (record->valid) {
        candidates = vertices_to_remeasure(s, tolerance, *record, keys);
        measure_all = false;
      }
    }
    const std::vector<FarPoint> far =
        far_input_vertices(s, *output, tolerance, measure_all ? nullptr : &candidates);
    if (first_round && record) {
      // Every vertex not far now is within the tolerance of one of these triangles.
      record->measured = std::move(keys);
      record->far.clear();
      for (const FarPoint& f : far) record->far.push_back(f.input_vertex);
      record->valid = true;
    }
    if (far.empty()) break;
    candidates.clear();
    for (const FarPoint& f : far) candidates.push_back(f.input_vertex);
    measure_all = false;
    std::vector<char> stalled(far.size(), 0);
    for (std::size_t i = 0; i < far.size(); ++i) {
      const std::uint32_t v = far[i].input_vertex;
      const auto it = std::lower_bound(previous.begin(), previous.end(), v,
                                       [](const auto& entry, std::uint32_t key) {
                                         return entry.first < key;
                                       });
      const double before = it != previous.end() && it->first == v
                                ? it->second
                                : std::numeric_limits<double>::infinity();
      stalled[i] = far[i].distance > kStalled * before;
    }
    previous.clear();
    for (const FarPoint& f : far) previous.emplace_back(f.input_vertex, f.distance);
    std::sort(previous.begin(), previous.end());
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
          return placed &&
                 split_keeps_validity(s, e, q, dq, &worst,
                                      SplitChordGuard::kNoFartherThanReplaced) &&
                 worst >= min_alpha;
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
