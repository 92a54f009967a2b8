#pragma once
// Shared by the remesh_* tests: the pipeline up to remeshing (prepare, control space from a
// uniform size or from the mesh's curvature, triangulation, reference geometry) and property
// checks on the result (metric lengths, α, closedness, boundary loops).

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "acsmesh/metric_length.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/polygon_triangulation.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/reference_geometry.hpp"
#include "acsmesh/remesher.hpp"
#include "acsmesh/source_generation.hpp"
#include "acsmesh/triangle_bvh.hpp"
#include "acsmesh/uniform_grid_control_space.hpp"

namespace acsmesh::testing {

struct RemeshPipeline {
  PreparedMesh prepared;
  TriangulatedMesh triangles;
  std::unique_ptr<ControlSpace> cs;
  std::unique_ptr<ReferenceGeometry> reference;
};

// A flat n×n grid plate in z = 0 with the given spacing, two triangles a cell (diagonal from
// the cell's min corner); point (i, j) is points[j·(n+1) + i], for tests to move.
inline PolygonSoup flat_grid_plate(int n, double spacing) {
  PolygonSoup soup;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) soup.points.emplace_back(spacing * i, spacing * j, 0.0);
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      const std::uint32_t t0[3] = {a, b, c}, t1[3] = {a, c, d};
      soup.add_face(t0);
      soup.add_face(t1);
    }
  }
  return soup;
}

// flat_grid_plate(n, 1/n) with its inner vertices jittered by up to 15 % of the spacing and
// bent into waves: most edges are far shorter than the sizes tests ask for, and the grid's
// symmetry, which ties many tests, is broken.
inline PolygonSoup jittered_wavy_plate(int n) {
  PolygonSoup soup = flat_grid_plate(n, 1.0 / n);
  std::uint32_t state = 12345;
  auto jitter = [&] {  // a small LCG: the same plate on every platform
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / (1u << 24) - 0.5) * 0.3 / n;
  };
  for (Eigen::Vector3d& p : soup.points) {
    if (p.x() > 0 && p.x() < 1) p.x() += jitter();
    if (p.y() > 0 && p.y() < 1) p.y() += jitter();
    p.z() = 0.05 * std::sin(6.0 * p.x()) * std::cos(5.0 * p.y());
  }
  return soup;
}

// Input prepared, with an isotropic control space asking for size h everywhere.
inline RemeshPipeline uniform_pipeline(PolygonSoup soup, double h) {
  RemeshPipeline r;
  r.prepared = prepare_mesh(std::move(soup));
  ControlSpaceParameters cp;
  cp.h_min = h;
  cp.h_max = h;
  r.cs = std::make_unique<UniformGridControlSpace>(bounding_box(r.prepared.mesh), cp, 4);
  r.triangles = triangulate_polygons(r.prepared);
  r.reference = std::make_unique<ReferenceGeometry>(r.prepared, r.triangles, *r.cs);
  return r;
}

// Input prepared, with the curvature control space of the CLI at default parameters
// (isotropic when gamma_a = 1).
inline RemeshPipeline curvature_pipeline(PolygonSoup soup, double gamma_a = 1.0) {
  RemeshPipeline r;
  r.prepared = prepare_mesh(std::move(soup));
  SourceGenerationOptions so = SourceGenerationOptions::for_diagonal(r.prepared.diagonal);
  so.sizing.gamma_a = gamma_a;
  GeneratedSources g = generate_mesh_sources(r.prepared, so);
  ControlSpaceParameters cp;
  cp.h_min = so.sizing.h_min;
  cp.h_max = so.sizing.h_max;
  auto octree = std::make_unique<OctreeControlSpace>(bounding_box(r.prepared.mesh), cp);
  octree->build(g.sources, BuildMethod::kIntersection);
  r.cs = std::move(octree);
  r.triangles = triangulate_polygons(r.prepared);
  r.reference = std::make_unique<ReferenceGeometry>(r.prepared, r.triangles, *r.cs);
  return r;
}

inline RemeshResult run_remesh(const RemeshPipeline& p, const RemeshParameters& params = {}) {
  return remesh(p.triangles, *p.reference, *p.cs, params);
}

// Share of edges whose metric length (midpoint rule) lies in [1/√2, √2].
inline double share_in_range(const TriMesh& m, const ControlSpace& cs) {
  std::size_t in = 0, n = 0;
  for (auto e : m.edges()) {
    const auto h = m.halfedge_handle(e, 0);
    const Eigen::Vector3d a = to_eigen(m.point(m.from_vertex_handle(h)));
    const Eigen::Vector3d b = to_eigen(m.point(m.to_vertex_handle(h)));
    const double l = edge_length_midpoint(cs.metric_at(a), cs.metric_at(b), b - a);
    in += (l >= 1 / std::sqrt(2.0) && l <= std::sqrt(2.0)) ? 1 : 0;
    ++n;
  }
  return n ? static_cast<double>(in) / n : 0.0;
}

// Smallest metric α = 4√3·A/Σℓ² over the faces (metric at the centroid); negative if inverted
// against the face normal of the closest input triangle.
inline double min_alpha(const TriMesh& m, const ControlSpace& cs, const ReferenceGeometry& ref,
                        double below = 0.2, std::size_t* count_below = nullptr) {
  double worst = 2.0;
  if (count_below) *count_below = 0;
  for (auto f : m.faces()) {
    auto it = m.cfv_iter(f);
    const Eigen::Vector3d a = to_eigen(m.point(*it)), b = to_eigen(m.point(*++it)),
                          c = to_eigen(m.point(*++it));
    const Eigen::Matrix3d t = cs.metric_at((a + b + c) / 3).inverse_length_form();
    const Eigen::Vector3d ma = t * a, mb = t * b, mc = t * c;
    const double sum = (mb - ma).squaredNorm() + (mc - mb).squaredNorm() + (ma - mc).squaredNorm();
    double alpha = 2 * std::sqrt(3.0) * (mb - ma).cross(mc - ma).norm() / sum;
    const SurfaceProjection sp = ref.closest_on_input((a + b + c) / 3);
    if ((b - a).cross(c - a).dot(sp.normal) <= 0) alpha = -alpha;
    worst = std::min(worst, alpha);
    if (count_below && alpha < below) ++*count_below;
  }
  return worst;
}

// Share of triangle angles below 30 degrees.
inline double share_small_angles(const TriMesh& m) {
  std::size_t small = 0, n = 0;
  for (auto f : m.faces()) {
    std::vector<Eigen::Vector3d> p;
    for (auto v : m.fv_range(f)) p.push_back(to_eigen(m.point(v)));
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d u = p[(i + 1) % 3] - p[i], w = p[(i + 2) % 3] - p[i];
      const double angle = std::atan2(u.cross(w).norm(), u.dot(w)) * 180 / M_PI;
      small += angle < 30 ? 1 : 0;
      ++n;
    }
  }
  return n ? static_cast<double>(small) / n : 0.0;
}

// Number of boundary loops (cycles of boundary halfedges).
template <typename Mesh>
int boundary_loops(const Mesh& m) {
  std::set<int> seen;
  int loops = 0;
  for (auto h : m.halfedges()) {
    if (!m.is_boundary(h) || seen.count(h.idx())) continue;
    ++loops;
    auto g = h;
    do {
      seen.insert(g.idx());
      g = m.next_halfedge_handle(g);
    } while (g != h && !seen.count(g.idx()));
  }
  return loops;
}

// Euler characteristic V − E + F.
template <typename Mesh>
long euler_characteristic(const Mesh& m) {
  return static_cast<long>(m.n_vertices()) - static_cast<long>(m.n_edges()) +
         static_cast<long>(m.n_faces());
}

// Largest distance of an output vertex or edge midpoint to the input triangles.
inline double max_distance_to_input(const TriMesh& m, const ReferenceGeometry& ref) {
  double worst = 0;
  for (auto e : m.edges()) {
    const auto h = m.halfedge_handle(e, 0);
    const Eigen::Vector3d a = to_eigen(m.point(m.from_vertex_handle(h)));
    const Eigen::Vector3d b = to_eigen(m.point(m.to_vertex_handle(h)));
    for (const Eigen::Vector3d& q : {a, Eigen::Vector3d(0.5 * (a + b))}) {
      worst = std::max(worst, (ref.closest_on_input(q).point - q).norm());
    }
  }
  return worst;
}

// Largest distance from the input triangles of the live edges' midpoints and quarter points,
// where the Hausdorff guard checks every chord it accepts.
inline double max_guard_point_distance(const TriMesh& m, const ReferenceGeometry& ref) {
  const TriangleBvh& input = ref.input_triangles();
  double worst = 0.0;
  for (auto e : m.edges()) {
    if (m.has_edge_status() && m.status(e).deleted()) continue;
    const auto h = m.halfedge_handle(e, 0);
    const Eigen::Vector3d a = to_eigen(m.point(m.from_vertex_handle(h)));
    const Eigen::Vector3d b = to_eigen(m.point(m.to_vertex_handle(h)));
    for (double t : {0.25, 0.5, 0.75}) {
      worst = std::max(worst, std::sqrt(input.closest_point(a + t * (b - a)).squared_distance));
    }
  }
  return worst;
}

}  // namespace acsmesh::testing
