#include "acsmesh/polygon_triangulation.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "acsmesh/triangle_quality.hpp"
#include "mesh/growth_room.hpp"

namespace acsmesh {
namespace {

// How usable an ear is, best last; ears are compared by (rank, quality).
enum class EarRank : int {
  kRefusedDiagonal = 0,  // its cut duplicates an existing edge: only as a last resort
  kReflex = 1,           // zero or negative area in the polygon plane
  kOverlapping = 2,      // convex but another corner lies in it or on its sides
  kValid = 3,
};

struct Ear {
  EarRank rank = EarRank::kRefusedDiagonal;
  double quality = -std::numeric_limits<double>::infinity();
  bool better_than(const Ear& o) const {
    return rank != o.rank ? rank > o.rank : quality > o.quality;
  }
};

double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

class EarClipper {
 public:
  EarClipper(std::span<const Eigen::Vector3d> loop,
             const std::function<bool(std::uint32_t, std::uint32_t)>* allowed)
      : loop_(loop), allowed_(allowed), n_(static_cast<std::uint32_t>(loop.size())) {
    project();
    prev_.resize(n_);
    next_.resize(n_);
    for (std::uint32_t i = 0; i < n_; ++i) {
      prev_[i] = (i + n_ - 1) % n_;
      next_[i] = (i + 1) % n_;
    }
    ears_.resize(n_);
  }

  std::vector<std::array<std::uint32_t, 3>> run() {
    std::vector<std::array<std::uint32_t, 3>> out;
    out.reserve(n_ - 2);
    std::uint32_t remaining = n_;
    std::uint32_t start = 0;  // any live corner
    for (std::uint32_t i = 0; i < n_; ++i) ears_[i] = evaluate(i, remaining);
    while (remaining > 3) {
      // Small polygons are re-evaluated whole so that an ear freed by a distant clip is seen;
      // large ones keep cached ears (a valid ear stays valid when corners go away).
      std::uint32_t best = pick(start);
      if (remaining <= kFullRefresh || ears_[best].rank != EarRank::kValid) {
        std::uint32_t i = start;
        do {
          ears_[i] = evaluate(i, remaining);
          i = next_[i];
        } while (i != start);
        best = pick(start);
      }
      const std::uint32_t a = prev_[best], b = next_[best];
      out.push_back({a, best, b});
      next_[a] = b;
      prev_[b] = a;
      --remaining;
      start = a;
      ears_[a] = evaluate(a, remaining);
      ears_[b] = evaluate(b, remaining);
    }
    out.push_back({prev_[start], start, next_[start]});
    return out;
  }

 private:
  static constexpr std::uint32_t kFullRefresh = 64;

  // Coordinates in the Newell plane, oriented so that the loop turns counter-clockwise.
  void project() {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : loop_) c += p;
    c /= static_cast<double>(n_);
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (std::uint32_t i = 0; i < n_; ++i) {
      normal += (loop_[i] - c).cross(loop_[(i + 1) % n_] - c);
    }
    if (!(normal.norm() > 0) || !normal.allFinite()) normal = Eigen::Vector3d::UnitZ();
    normal.normalize();
    const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
    q_.resize(n_);
    Eigen::AlignedBox2d box;
    for (std::uint32_t i = 0; i < n_; ++i) {
      const Eigen::Vector3d d = loop_[i] - c;
      q_[i] = {d.dot(u), d.dot(v)};
      box.extend(q_[i]);
    }
    // Areas below this (relative to the polygon's squared extent) count as zero.
    const double extent = box.isEmpty() ? 0.0 : box.diagonal().norm();
    area_eps_ = 1e-12 * extent * extent;
  }

  std::uint32_t pick(std::uint32_t start) const {
    std::uint32_t best = start;
    for (std::uint32_t i = next_[start]; i != start; i = next_[i]) {
      if (ears_[i].better_than(ears_[best])) best = i;
    }
    return best;
  }

  Ear evaluate(std::uint32_t i, std::uint32_t remaining) const {
    const std::uint32_t a = prev_[i], b = next_[i];
    Ear ear;
    ear.quality = alpha_quality(loop_[a], loop_[i], loop_[b]);
    // The last triangle closes the loop and needs no new cut.
    if (remaining > 3 && allowed_ && !(*allowed_)(a, b)) return ear;
    const double area = orient(q_[a], q_[i], q_[b]);
    if (!(area > area_eps_)) {
      ear.rank = EarRank::kReflex;
      ear.quality = area;  // least inverted first
      return ear;
    }
    ear.rank = EarRank::kValid;
    for (std::uint32_t k = next_[b]; k != a; k = next_[k]) {
      const Eigen::Vector2d& p = q_[k];
      // A corner repeated at the same place (a polygon touching itself) does not block.
      if (p == q_[a] || p == q_[i] || p == q_[b]) continue;
      if (orient(q_[a], q_[i], p) >= -area_eps_ && orient(q_[i], q_[b], p) >= -area_eps_ &&
          orient(q_[b], q_[a], p) >= -area_eps_) {
        ear.rank = EarRank::kOverlapping;
        break;
      }
    }
    return ear;
  }

  std::span<const Eigen::Vector3d> loop_;
  const std::function<bool(std::uint32_t, std::uint32_t)>* allowed_;
  std::uint32_t n_;
  std::vector<Eigen::Vector2d> q_;
  double area_eps_ = 0;
  std::vector<std::uint32_t> prev_, next_;
  std::vector<Ear> ears_;
};

std::vector<std::array<std::uint32_t, 3>> triangulate(
    std::span<const Eigen::Vector3d> loop,
    const std::function<bool(std::uint32_t, std::uint32_t)>* allowed) {
  if (loop.size() < 3) return {};
  if (loop.size() == 3) return {{0, 1, 2}};
  return EarClipper(loop, allowed).run();
}

}  // namespace

std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(
    std::span<const Eigen::Vector3d> loop) {
  return triangulate(loop, nullptr);
}

std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(
    std::span<const Eigen::Vector3d> loop,
    const std::function<bool(std::uint32_t, std::uint32_t)>& diagonal_allowed) {
  return triangulate(loop, &diagonal_allowed);
}

TriangulatedMesh triangulate_polygons(const PreparedMesh& prepared) {
  // The polygons are split in a copy of the prepared halfedge mesh (insert_edge), so that
  // every vertex, edge and face index stays what it was and cut edges (two boundary edges on
  // the same vertex pair) stay cut; the TriMesh then takes that connectivity as it is.
  const PolyMesh& input = prepared.mesh;
  const std::size_t polygon_count = input.n_faces(), polygon_edges = input.n_edges();
  TriangulatedMesh out;
  // Released before assign() sizes it (TriangulatedMesh: nothing reads it before the remesh).
  out.mesh.release_face_normals();
  out.face_polygon.resize(polygon_count);
  for (std::size_t f = 0; f < polygon_count; ++f) out.face_polygon[f] = std::uint32_t(f);
  out.edge_flags.assign(polygon_edges, 0);
  std::copy(prepared.edge_flags.begin(),
            prepared.edge_flags.begin() +
                static_cast<std::ptrdiff_t>(std::min(polygon_edges, prepared.edge_flags.size())),
            out.edge_flags.begin());
  out.vertex_flags = prepared.vertex_flags;
  // An all-triangle input (scans, most reconstructions) needs no copy to cut polygons in:
  // bunny_loop2's 1.1 M-face halfedge mesh was copied twice.
  const bool all_triangles = std::none_of(input.faces_begin(), input.faces_end(), [&](auto f) {
    return !input.status(f).deleted() && input.valence(f) > 3;
  });
  if (all_triangles) {
    reserve_growth_room(out.mesh, input.n_vertices(), input.n_edges(), input.n_faces());
    out.mesh.assign(input);
    return out;
  }
  PolyMesh work = input;

  std::vector<OpenMesh::HalfedgeHandle> out_halfedge;  // per loop corner: to the next corner
  std::vector<OpenMesh::VertexHandle> corners;
  std::vector<Eigen::Vector3d> loop;
  // A cut must not join two vertices already joined, by a polygon edge or an earlier diagonal.
  const std::function<bool(std::uint32_t, std::uint32_t)> allowed = [&](std::uint32_t i,
                                                                        std::uint32_t j) {
    return !work.find_halfedge(corners[i], corners[j]).is_valid() &&
           !work.find_halfedge(corners[j], corners[i]).is_valid();
  };
  for (std::size_t fi = 0; fi < polygon_count; ++fi) {
    const OpenMesh::FaceHandle f(static_cast<int>(fi));
    if (work.status(f).deleted() || work.valence(f) <= 3) continue;
    corners.clear();
    loop.clear();
    out_halfedge.clear();
    for (auto h : work.fh_range(f)) {
      out_halfedge.push_back(h);
      corners.push_back(work.from_vertex_handle(h));
      loop.push_back(to_eigen(work.point(corners.back())));
    }
    const auto triangles = triangulate_polygon(loop, allowed);
    // Clipping order: each ear (a, i, b) has a→i and i→b on the remaining polygon. The last
    // triangle is what remains of the face.
    for (std::size_t k = 0; k + 1 < triangles.size(); ++k) {
      const auto [a, i, b] = triangles[k];
      const auto closing = work.insert_edge(out_halfedge[i], out_halfedge[a]);  // b→a
      out_halfedge[a] = work.opposite_halfedge_handle(closing);                 // a→b
      out.face_polygon.push_back(static_cast<std::uint32_t>(fi));
    }
  }
  out.face_polygon.resize(work.n_faces());
  reserve_growth_room(out.mesh, work.n_vertices(), work.n_edges(), work.n_faces());
  out.mesh.assign(work);
  out.edge_flags.resize(out.mesh.n_edges(), 0);  // diagonals are not features
  return out;
}

}  // namespace acsmesh
