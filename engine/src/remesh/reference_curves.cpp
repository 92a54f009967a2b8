// Reference curves: chains of boundary/sharp input edges between corners (or closed loops) and
// projection onto them by a local chord-length quadratic fit around the nearest segment.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "acsmesh/prepared_mesh.hpp"
#include "remesh/reference_data.hpp"

namespace acsmesh {

void ReferenceGeometry::Data::build_curves(const TriMesh& mesh,
                                           const std::vector<std::uint8_t>& edge_flags,
                                           const std::vector<std::uint8_t>& vertex_flags) {
  // Dense while the walks need them as marks; kept sparse (few edges are features).
  std::vector<std::uint32_t> edge_curve(mesh.n_edges(), kNoCurve);
  std::vector<std::uint32_t> vertex_curve(mesh.n_vertices(), kNoCurve);
  auto is_feature = [&](OpenMesh::EdgeHandle e) {
    return (edge_flags[e.idx()] & (kEdgeBoundary | kEdgeSharp)) != 0;
  };
  std::vector<int> degree(mesh.n_vertices(), 0);
  for (auto e : mesh.edges()) {
    if (!is_feature(e)) continue;
    ++degree[mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx()];
    ++degree[mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)).idx()];
  }
  // A chain passes through a vertex only when it has exactly two feature edges and no corner.
  auto is_stop = [&](OpenMesh::VertexHandle v) {
    return (vertex_flags[v.idx()] & kVertexCorner) != 0 || degree[v.idx()] != 2;
  };
  // The face whose winding runs along the chain first, then the one across it.
  auto segment_triangles = [&](OpenMesh::HalfedgeHandle along) {
    std::array<std::uint32_t, 2> sides{kNoTriangle, kNoTriangle};
    const auto f0 = mesh.face_handle(along);
    const auto f1 = mesh.face_handle(mesh.opposite_halfedge_handle(along));
    if (f0.is_valid()) sides[0] = static_cast<std::uint32_t>(f0.idx());
    if (f1.is_valid()) sides[1] = static_cast<std::uint32_t>(f1.idx());
    return sides;
  };
  // Walks from halfedge h (whose edge is unassigned) until a stop vertex or back to start.
  auto walk = [&](OpenMesh::HalfedgeHandle h) {
    remesh_ops::Curve c;
    const auto id = static_cast<std::uint32_t>(curves.size());
    const auto start = mesh.from_vertex_handle(h);
    c.vertices.push_back(static_cast<std::uint32_t>(start.idx()));
    while (true) {
      const auto e = mesh.edge_handle(h);
      edge_curve[e.idx()] = id;
      c.segment_triangles.push_back(segment_triangles(h));
      const auto v = mesh.to_vertex_handle(h);
      c.vertices.push_back(static_cast<std::uint32_t>(v.idx()));
      if (v == start) {
        c.closed = true;
        break;
      }
      if (is_stop(v)) break;
      vertex_curve[v.idx()] = id;
      OpenMesh::HalfedgeHandle next;
      for (auto out : mesh.voh_range(v)) {
        const auto oe = mesh.edge_handle(out);
        if (is_feature(oe) && edge_curve[oe.idx()] == kNoCurve) {
          next = out;
          break;
        }
      }
      if (!next.is_valid()) break;
      h = next;
    }
    curves.push_back(std::move(c));
  };
  for (auto v : mesh.vertices()) {
    if (degree[v.idx()] == 0 || !is_stop(v)) continue;
    for (auto h : mesh.voh_range(v)) {
      const auto e = mesh.edge_handle(h);
      if (is_feature(e) && edge_curve[e.idx()] == kNoCurve) walk(h);
    }
  }
  // What remains are closed loops without a corner: every vertex on them is a curve vertex.
  for (auto e : mesh.edges()) {
    if (!is_feature(e) || edge_curve[e.idx()] != kNoCurve) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    vertex_curve[mesh.from_vertex_handle(h).idx()] = static_cast<std::uint32_t>(curves.size());
    walk(h);
  }
  edge_curves = remesh_ops::SparseCurveIndex(edge_curve);
  vertex_curves = remesh_ops::SparseCurveIndex(vertex_curve);
}

namespace {

// Closest point of segment a-b to p as the parameter u in [0,1].
double segment_parameter(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (!(l2 > 0)) return 0.0;
  return std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
}

}  // namespace

CurveProjection ReferenceGeometry::project_to_curve(std::uint32_t curve, const Eigen::Vector3d& p,
                                                    std::uint32_t hint) const {
  const Data& d = *d_;
  const remesh_ops::Curve& c = d.curves.at(curve);
  const auto nseg = static_cast<std::uint32_t>(c.vertices.size() - 1);
  auto seg_d2 = [&](std::uint32_t s, double& u) {
    const Eigen::Vector3d& a = d.points[c.vertices[s]];
    const Eigen::Vector3d& b = d.points[c.vertices[s + 1]];
    u = segment_parameter(p, a, b);
    return (a + u * (b - a) - p).squaredNorm();
  };
  std::uint32_t best = 0;
  double best_u = 0, best_d2 = std::numeric_limits<double>::infinity();
  auto consider = [&](std::uint32_t s) {
    double u;
    const double d2 = seg_d2(s, u);
    if (d2 < best_d2 || (d2 == best_d2 && s < best)) {
      best_d2 = d2;
      best = s;
      best_u = u;
      return true;
    }
    return false;
  };
  if (hint < nseg) {
    // Walk along the chain while a neighbouring segment is closer.
    consider(hint);
    for (std::uint32_t step = 0; step < nseg; ++step) {
      const std::uint32_t s = best;
      if (s > 0 || c.closed) consider(s > 0 ? s - 1 : nseg - 1);
      if (s + 1 < nseg || c.closed) consider(s + 1 < nseg ? s + 1 : 0);
      if (best == s) break;
    }
  } else {
    for (std::uint32_t s = 0; s < nseg; ++s) consider(s);
  }

  CurveProjection r;
  r.segment = best;
  r.triangle = c.segment_triangles[best][0];
  r.other_triangle = c.segment_triangles[best][1];
  const Eigen::Vector3d& a = d.points[c.vertices[best]];
  const Eigen::Vector3d& b = d.points[c.vertices[best + 1]];
  r.point = a + best_u * (b - a);
  r.tangent = (b - a).norm() > 0 ? Eigen::Vector3d((b - a).normalized()) : Eigen::Vector3d::UnitX();
  r.on_fit = false;

  // Local quadratic fit x(t) over the chord length t around the segment.
  const int k = std::max(1, d.options.curve_fit_points_each_side);
  const auto nv = static_cast<int>(c.vertices.size());
  auto vertex_at = [&](int i) -> const Eigen::Vector3d* {
    if (c.closed) {
      const int m = nv - 1;  // the last vertex repeats the first
      return &d.points[c.vertices[((i % m) + m) % m]];
    }
    return (i >= 0 && i < nv) ? &d.points[c.vertices[i]] : nullptr;
  };
  const int s = static_cast<int>(best);
  // Points before the segment (walking back), the segment, points after; t = 0 at a.
  double t = 0;
  const Eigen::Vector3d* prev = &a;
  std::vector<std::pair<double, Eigen::Vector3d>> samples{{0.0, a}};
  for (int i = s - 1; i >= s - k; --i) {
    if (c.closed && k * 2 + 2 > nv - 1) break;  // short loops: do not wrap onto ourselves
    const Eigen::Vector3d* q = vertex_at(i);
    if (!q) break;
    t -= (*q - *prev).norm();
    samples.emplace_back(t, *q);
    prev = q;
  }
  t = 0;
  prev = &a;
  for (int i = s + 1; i <= s + 1 + k; ++i) {
    if (c.closed && i > s + 1 && k * 2 + 2 > nv - 1) break;
    const Eigen::Vector3d* q = vertex_at(i);
    if (!q) break;
    t += (*q - *prev).norm();
    samples.emplace_back(t, *q);
    prev = q;
  }
  if (samples.size() < 4) return r;  // too few for a least-squares quadratic: the polyline
  const double t_star = best_u * (b - a).norm();
  double scale = 0;
  for (const auto& sm : samples) scale = std::max(scale, std::abs(sm.first - t_star));
  if (!(scale > 0)) return r;
  Eigen::MatrixXd A(samples.size(), 3);
  Eigen::MatrixXd B(samples.size(), 3);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double x = (samples[i].first - t_star) / scale;
    A(i, 0) = 1;
    A(i, 1) = x;
    A(i, 2) = x * x;
    B.row(i) = samples[i].second.transpose();
  }
  const Eigen::Matrix3d ata = A.transpose() * A;
  Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
  if (ldlt.info() != Eigen::Success) return r;
  const Eigen::MatrixXd coef = ldlt.solve(A.transpose() * B);  // 3x3: rows = 1, x, x²
  if (!coef.allFinite()) return r;
  double residual = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3d f = (A.row(i) * coef).transpose();
    residual = std::max(residual, (f - samples[i].second).norm());
  }
  const Eigen::Vector3d q = coef.row(0).transpose();
  if (residual > d.max_deviation || (q - r.point).norm() > d.max_deviation) return r;
  r.point = q;
  const Eigen::Vector3d tangent = coef.row(1).transpose();
  if (tangent.norm() > 0) r.tangent = tangent.normalized();
  r.on_fit = true;
  return r;
}

}  // namespace acsmesh
