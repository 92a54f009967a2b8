// Sharp edges (paper §7): an interior edge is a candidate when n0·n1 < cos(sharp_angle). Chain
// filtering then favours continuous feature lines, after Jurczyk's setBoundarySharpEdges:
//  1. a candidate whose two end vertices touch no other feature edge is dropped (noise);
//  2. a dangling chain end (a vertex with exactly one feature edge) is extended through the
//     most collinear non-feature edge (cos of the turn > 0.866, i.e. < 30°) provided that edge
//     is still fairly creased: n0·n1 < cos_t + (1 − cos_t)/2, half way in cosine from the
//     threshold to flat (0.75 ≈ 41° for 60°). Extension repeats from the new end vertex until
//     no edge qualifies or the chain meets another feature edge.
// Faces whose normal is noise are never a side of a candidate: near-degenerate faces (quality
// 2√3·|Newell|/Σℓ² below kDegenerateQuality, i.e. angles of a few hundredths of a degree) and
// folded flaps (a face turned over against at least two of its neighbours, as left by a bad
// hole fill). Scanned meshes such as the bunny have both; as features they pinned corners
// that the remesher could never move, leaving slivers and inverted triangles. The same holds
// for a tilted face: creased against two or more neighbours, agreeing with none (all below
// the relaxed cosine) and nearly reversed against none, while the neighbours agree with each
// other (no crease among them), as a noisy scan leaves single faces askew in smooth skin
// (bunny); a real crease that turns at a vertex still has one neighbour on the face's own
// side. A face nearly reversed against a neighbour stays a feature: remeshed smooth, the
// output there would face against it.
// Close parallel candidates: where two feature edges of one face leave a vertex less than
// kParallelDegrees apart, the face is a sliver bevel splitting one crease into two (camelhead's
// neck, bunny's noisy creases); the weaker candidate (larger n0·n1; never a boundary edge) is
// dropped and cannot come back by chain completion. Two feature curves that close cannot be
// meshed without a triangle that thin (α < 0.2 below ~6.6°).

#include <cmath>
#include <deque>
#include <numbers>

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {
namespace {

constexpr double kContinueCos = 0.866;
constexpr double kDegenerateQuality = 1e-3;
constexpr double kFoldCos = -0.5;      // neighbours this opposed are folded onto each other
constexpr double kReversedCos = -0.7;  // a tilted face this far over one neighbour is kept
constexpr double kParallelDegrees = 10.0;

Eigen::Vector3d pt(const PolyMesh& mesh, OpenMesh::VertexHandle v) {
  const OpenMesh::Vec3d& p = mesh.point(v);
  return {p[0], p[1], p[2]};
}

// Face f's unit normal, as compute_face_normals set it (the prepared mesh keeps no second copy).
Eigen::Vector3d face_normal(const PolyMesh& mesh, int f) {
  return to_eigen(mesh.normal(OpenMesh::FaceHandle(f)));
}

// 1 for faces whose normal says nothing about the surface: near-degenerate, folded or tilted.
std::vector<std::uint8_t> faces_with_noisy_normals(const PolyMesh& mesh, double cos_t,
                                                   double relaxed) {
  std::vector<std::uint8_t> noisy(mesh.n_faces(), 0);
  std::vector<int> around;
  for (OpenMesh::FaceHandle f : mesh.faces()) {
    Eigen::Vector3d newell = Eigen::Vector3d::Zero();
    double sum_len2 = 0;
    int opposed = 0, reversed = 0, creased = 0, agreeing = 0;
    around.clear();
    for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f)) {
      const Eigen::Vector3d a = pt(mesh, mesh.from_vertex_handle(h));
      const Eigen::Vector3d b = pt(mesh, mesh.to_vertex_handle(h));
      newell += a.cross(b);
      sum_len2 += (b - a).squaredNorm();
      const OpenMesh::FaceHandle g = mesh.opposite_face_handle(h);
      if (!g.is_valid()) continue;
      const double c = face_normal(mesh, f.idx()).dot(face_normal(mesh, g.idx()));
      opposed += c < kFoldCos;
      reversed += c < kReversedCos;
      creased += c < cos_t;
      agreeing += c >= relaxed;
      around.push_back(g.idx());
    }
    const bool degenerate =
        !(2.0 * std::sqrt(3.0) * newell.norm() >= kDegenerateQuality * sum_len2);
    bool tilted = creased >= 2 && agreeing == 0 && reversed == 0;
    for (std::size_t i = 0; tilted && i < around.size(); ++i) {
      for (std::size_t j = i + 1; tilted && j < around.size(); ++j) {
        tilted = face_normal(mesh, around[i]).dot(face_normal(mesh, around[j])) >= cos_t;
      }
    }
    noisy[f.idx()] = degenerate || opposed >= 2 || tilted;
  }
  return noisy;
}

}  // namespace

void detect_sharp_edges(const PolyMesh& mesh, const PrepOptions& options,
                        std::vector<std::uint8_t>& edge_flags, PrepReport& report) {
  if (!options.detect_sharp_edges) return;
  const double cos_t = std::cos(options.sharp_angle_degrees * std::numbers::pi / 180.0);
  const double relaxed = cos_t + 0.5 * (1.0 - cos_t);
  const std::size_t ne = mesh.n_edges();
  const std::vector<std::uint8_t> noisy = faces_with_noisy_normals(mesh, cos_t, relaxed);

  // n0·n1 of an interior edge; 2 (never sharp) on the boundary or beside a noisy face.
  const auto normal_dot = [&](std::size_t e) {
    const OpenMesh::FaceHandle f0 = mesh.face_handle(OpenMesh::HalfedgeHandle(2 * int(e)));
    const OpenMesh::FaceHandle f1 = mesh.face_handle(OpenMesh::HalfedgeHandle(2 * int(e) + 1));
    if (!f0.is_valid() || !f1.is_valid()) return 2.0;
    if (noisy[f0.idx()] || noisy[f1.idx()]) return 2.0;
    return face_normal(mesh, f0.idx()).dot(face_normal(mesh, f1.idx()));
  };
  const auto ends = [&](std::size_t e) {
    const OpenMesh::HalfedgeHandle h(2 * int(e));
    return std::pair{mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx()};
  };

  std::vector<std::uint32_t> candidates;
  for (std::size_t e = 0; e < ne; ++e) {
    const bool boundary = (edge_flags[e] & kEdgeBoundary) != 0;
    if (!boundary && normal_dot(e) < cos_t) candidates.push_back(static_cast<std::uint32_t>(e));
  }
  report.sharp_candidates = candidates.size();

  // Close parallel candidates, face by face in index order (deterministic).
  std::vector<std::uint8_t> state(ne, 0);  // 1 candidate, 2 dropped as a close parallel
  for (std::uint32_t e : candidates) state[e] = 1;
  const double parallel_cos = std::cos(kParallelDegrees * std::numbers::pi / 180.0);
  for (OpenMesh::FaceHandle f : mesh.faces()) {
    for (OpenMesh::HalfedgeHandle h0 : mesh.fh_range(f)) {
      const OpenMesh::HalfedgeHandle h1 = mesh.next_halfedge_handle(h0);
      const int e0 = mesh.edge_handle(h0).idx(), e1 = mesh.edge_handle(h1).idx();
      const bool b0 = (edge_flags[e0] & kEdgeBoundary) != 0,
                 b1 = (edge_flags[e1] & kEdgeBoundary) != 0;
      if (!(state[e0] == 1 || b0) || !(state[e1] == 1 || b1) || (b0 && b1)) continue;
      const Eigen::Vector3d v = pt(mesh, mesh.to_vertex_handle(h0));
      const Eigen::Vector3d d0 = pt(mesh, mesh.from_vertex_handle(h0)) - v;
      const Eigen::Vector3d d1 = pt(mesh, mesh.to_vertex_handle(h1)) - v;
      if (!(d0.dot(d1) > parallel_cos * d0.norm() * d1.norm())) continue;
      const bool drop0 = b1 || (!b0 && normal_dot(e0) > normal_dot(e1));
      state[drop0 ? e0 : e1] = 2;
      ++report.sharp_parallel_dropped;
    }
  }
  std::erase_if(candidates, [&](std::uint32_t e) { return state[e] == 2; });
  std::vector<std::uint32_t> feature_count(mesh.n_vertices(), 0);
  for (std::size_t e = 0; e < ne; ++e) {
    if ((edge_flags[e] & kEdgeBoundary) || state[e] == 1) {
      const auto [a, b] = ends(e);
      ++feature_count[a];
      ++feature_count[b];
    }
  }

  // Rule 1; the decisions do not interact (an isolated edge's ends have no other feature edge).
  for (std::uint32_t e : candidates) {
    const auto [a, b] = ends(e);
    if (feature_count[a] == 1 && feature_count[b] == 1) {
      feature_count[a] = feature_count[b] = 0;
      ++report.sharp_isolated_dropped;
    } else {
      edge_flags[e] |= kEdgeSharp;
    }
  }

  // Rule 2, from every dangling end in vertex order.
  std::deque<int> open_ends;
  for (std::size_t v = 0; v < feature_count.size(); ++v) {
    if (feature_count[v] == 1) open_ends.push_back(static_cast<int>(v));
  }
  const auto is_feature = [&](OpenMesh::EdgeHandle e) {
    return (edge_flags[e.idx()] & (kEdgeBoundary | kEdgeSharp)) != 0;
  };
  while (!open_ends.empty()) {
    const OpenMesh::VertexHandle v(open_ends.front());
    open_ends.pop_front();
    if (feature_count[v.idx()] != 1) continue;
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    for (OpenMesh::HalfedgeHandle h : mesh.voh_range(v)) {
      if (is_feature(mesh.edge_handle(h))) dir = pt(mesh, v) - pt(mesh, mesh.to_vertex_handle(h));
    }
    if (dir.squaredNorm() == 0.0) continue;
    dir.normalize();
    double best_cos = kContinueCos;
    OpenMesh::HalfedgeHandle best;
    for (OpenMesh::HalfedgeHandle h : mesh.voh_range(v)) {
      if (is_feature(mesh.edge_handle(h)) || state[mesh.edge_handle(h).idx()] == 2) continue;
      Eigen::Vector3d d = pt(mesh, mesh.to_vertex_handle(h)) - pt(mesh, v);
      if (d.squaredNorm() == 0.0) continue;
      const double c = dir.dot(d.normalized());
      if (c > best_cos) {
        best_cos = c;
        best = h;
      }
    }
    if (!best.is_valid()) continue;
    const OpenMesh::EdgeHandle be = mesh.edge_handle(best);
    if (!(normal_dot(be.idx()) < relaxed)) continue;
    edge_flags[be.idx()] |= kEdgeSharp;
    ++report.sharp_completed;
    ++feature_count[v.idx()];
    const int w = mesh.to_vertex_handle(best).idx();
    if (++feature_count[w] == 1) open_ends.push_back(w);
  }
}

}  // namespace acsmesh::prep
