// ReferenceGeometry construction: the input triangles with their adjacency, quadric patches
// each serving a polygon and its neighbours (fitted in parallel, written by index) and the
// feature curves.

#include "acsmesh/reference_geometry.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <limits>
#include <stdexcept>

#include "acsmesh/control_space.hpp"
#include "acsmesh/face_neighbourhood.hpp"
#include "acsmesh/polygon_triangulation.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/triangle_bvh.hpp"
#include "remesh/reference_data.hpp"

namespace acsmesh {

ReferenceGeometry::Data::Data() = default;
ReferenceGeometry::Data::~Data() = default;

namespace {

// Fits the patch of polygon f: a quadric over its neighbourhood within the tolerance, with
// fewer rings when the wider neighbourhood is not one quadric. `layers_fitted` receives the
// rings used by the accepted fit (0 when none fitted).
remesh_ops::Patch fit_patch(const PreparedMesh& prepared, const ControlSpace& cs,
                            const ReferenceOptions& o, double max_deviation,
                            NeighbourhoodGatherer& gatherer, FaceNeighbourhood& nb,
                            OpenMesh::FaceHandle f, int& layers_fitted) {
  remesh_ops::Patch patch;
  layers_fitted = 0;
  const Eigen::Vector3d normal = to_eigen(prepared.mesh.normal(f));
  for (int layers = std::max(1, o.patch_layers); layers >= 1; --layers) {
    NeighbourhoodOptions no;
    no.layers = layers;
    no.min_points = 6;
    no.max_layers = std::max(layers, 3);
    gatherer.gather(f, no, nb);
    if (static_cast<int>(nb.faces.size()) > o.max_patch_faces && layers > 1) continue;
    // The tolerance is a metric length along the normal: convert it to model units here.
    const double normal_metric =
        (cs.metric_at(nb.centre).inverse_length_form() * normal.normalized()).norm();
    double tol = normal_metric > 0 ? o.tolerance / normal_metric : max_deviation;
    tol = std::min(tol, max_deviation);
    const QuadricFit fit = QuadricFit::fit(nb.points, nb.centre, normal, tol);
    if (fit.ok()) {
      patch.surface = QuadricGraph<float>(fit.graph());
      patch.tolerance = static_cast<float>(tol);
      patch.fitted = true;
      layers_fitted = nb.layers_used;
      return patch;
    }
  }
  return patch;
}

// Sum of normal_of(u) over the input triangles u at t's corners (t itself once per corner).
// (Templated on the data type: ReferenceGeometry::Data is private to the class.)
template <typename Data, typename NormalOf>
Eigen::Vector3d sum_around_corners(const Data& d, std::uint32_t t, NormalOf&& normal_of) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::uint32_t v : d.triangles.at(t)) {
    for (std::uint32_t k = d.vertex_triangle_start[v]; k < d.vertex_triangle_start[v + 1]; ++k) {
      sum += normal_of(d.vertex_triangles[k]);
    }
  }
  return sum;
}

constexpr std::uint32_t kNoPatch = std::numeric_limits<std::uint32_t>::max();

// Groups the polygons around seeds, in index order: a seed claims the unclaimed polygons one
// and two steps away across non-feature edges. Their vertices are among the points the seed's
// quadric was fitted to (its two rings), so one quadric serves them all: 3.7 (bunny) to 4.5
// (bunny_loop2) polygons a patch. Claiming only the first ring gave 2.2: on bunny_loop2 twice
// the patches (34 MB more) and 0.27 s more fitting, and bunny's distance at --hausdorff 1e-3
// was 0.130 % of D against 0.105 % (more seams between patches).
std::vector<std::uint32_t> group_polygons(const PreparedMesh& prepared,
                                          std::vector<std::uint32_t>& seeds) {
  const PolyMesh& mesh = prepared.mesh;
  std::vector<std::uint32_t> patch_of(mesh.n_faces(), kNoPatch);
  // The polygon across each non-feature edge of f, claimed for id when unclaimed.
  auto claim_across = [&](OpenMesh::FaceHandle f, std::uint32_t id, auto&& then) {
    for (auto h : mesh.fh_range(f)) {
      if (prepared.is_feature_edge(mesh.edge_handle(h))) continue;
      const OpenMesh::FaceHandle g = mesh.opposite_face_handle(h);
      if (!g.is_valid()) continue;
      if (patch_of[g.idx()] == kNoPatch) patch_of[g.idx()] = id;
      then(g);
    }
  };
  for (auto f : mesh.faces()) {
    if (patch_of[f.idx()] != kNoPatch) continue;
    const auto id = static_cast<std::uint32_t>(seeds.size());
    seeds.push_back(static_cast<std::uint32_t>(f.idx()));
    patch_of[f.idx()] = id;
    claim_across(f, id, [&](OpenMesh::FaceHandle g) { claim_across(g, id, [](auto) {}); });
  }
  return patch_of;
}

}  // namespace

ReferencePatches::ReferencePatches(const PreparedMesh& prepared, const ControlSpace& cs,
                                   const ReferenceOptions& options)
    : d_(std::make_unique<Data>()) {
  const auto t0 = std::chrono::steady_clock::now();
  Data& d = *d_;
  d.options = options;
  d.diagonal = prepared.diagonal;
  d.max_deviation = options.max_deviation_relative * prepared.diagonal;
  const std::size_t nf = prepared.mesh.n_faces();
  // Seeds first; a claimed polygon whose seed has no fit over the full rings (a fallback to
  // fewer rings leaves it on the edge of the fitted points, or outside) gets its own fit.
  std::vector<std::uint32_t> seeds;
  d.polygon_patch = group_polygons(prepared, seeds);
  struct Worker {
    explicit Worker(const PreparedMesh& pm) : gatherer(pm) {}
    NeighbourhoodGatherer gatherer;
    FaceNeighbourhood nb;
  };
  tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(prepared); });
  auto fit_all = [&](std::size_t first_patch, std::vector<int>& layers) {
    layers.assign(seeds.size() - first_patch, 0);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(first_patch, seeds.size(), 64), [&](const auto& range) {
          Worker& w = workers.local();
          for (std::size_t k = range.begin(); k < range.end(); ++k) {
            d.patches[k] = fit_patch(prepared, cs, options, d.max_deviation, w.gatherer, w.nb,
                                     OpenMesh::FaceHandle(static_cast<int>(seeds[k])),
                                     layers[k - first_patch]);
          }
        });
  };
  std::vector<int> seed_layers;
  // Room for the own fits added below (at most one a polygon; address space until written):
  // growing the patches then reallocated bunny_loop2's 78 MB of them, old beside new, the
  // pipeline's memory peak (488 -> 558 MB).
  d.patches.reserve(nf);
  d.patches.resize(seeds.size());
  fit_all(0, seed_layers);
  const std::size_t grouped = seeds.size();
  const int full_rings = std::max(1, options.patch_layers);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t id = d.polygon_patch[f];
    if (id < grouped && seeds[id] != f && seed_layers[id] < full_rings) {
      d.polygon_patch[f] = static_cast<std::uint32_t>(seeds.size());
      seeds.push_back(f);
    }
  }
  if (seeds.size() > grouped) {
    std::vector<int> own_layers;
    d.patches.resize(seeds.size());
    fit_all(grouped, own_layers);
  }
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

ReferencePatches::~ReferencePatches() = default;
ReferencePatches::ReferencePatches(ReferencePatches&&) noexcept = default;
ReferencePatches& ReferencePatches::operator=(ReferencePatches&&) noexcept = default;

ReferenceGeometry::ReferenceGeometry(const PreparedMesh& prepared,
                                     const TriangulatedMesh& triangles, const ControlSpace& cs,
                                     const ReferenceOptions& options)
    : ReferenceGeometry(ReferencePatches(prepared, cs, options), triangles) {}

ReferenceGeometry::ReferenceGeometry(ReferencePatches fitted, const TriangulatedMesh& triangles)
    : d_(std::make_unique<Data>()) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!fitted.d_) throw std::invalid_argument("ReferenceGeometry: patches moved from");
  ReferencePatches::Data& from = *fitted.d_;
  Data& d = *d_;
  d.options = from.options;
  d.diagonal = from.diagonal;
  d.max_deviation = from.max_deviation;
  const TriMesh& tm = triangles.mesh;
  if (triangles.edge_flags.size() != tm.n_edges() ||
      triangles.vertex_flags.size() != tm.n_vertices() ||
      triangles.face_polygon.size() != tm.n_faces()) {
    throw std::invalid_argument("ReferenceGeometry: triangulated mesh flags do not match it");
  }
  std::vector<std::uint32_t> polygon_patch = std::move(from.polygon_patch);
  for (std::uint32_t p : triangles.face_polygon) {
    if (p >= polygon_patch.size()) {
      throw std::invalid_argument("ReferenceGeometry: face_polygon out of range");
    }
  }
  d.patches = std::move(from.patches);
  const double fitting_seconds = from.seconds;
  fitted.d_.reset();

  d.points.resize(tm.n_vertices());
  for (auto v : tm.vertices()) d.points[v.idx()] = to_eigen(tm.point(v));
  d.triangles.resize(tm.n_faces());
  d.triangle_patch.resize(tm.n_faces());
  for (auto f : tm.faces()) {
    int k = 0;
    for (auto v : tm.fv_range(f)) d.triangles[f.idx()][k++] = static_cast<std::uint32_t>(v.idx());
    d.triangle_patch[f.idx()] = polygon_patch[triangles.face_polygon[f.idx()]];
  }
  std::vector<std::uint32_t>().swap(polygon_patch);

  // Views d.points and d.triangles (fixed from here on) rather than a second copy of them.
  // Built before the vertex lists, which then reuse its build arrays' memory (bunny_loop2:
  // 27 MB of centroids; the stage's memory peak 254 -> 248 MB).
  d.bvh = std::make_unique<TriangleBvh>(TriangleBvh::viewing(d.points, d.triangles));

  d.vertex_triangle_start.assign(tm.n_vertices() + 1, 0);
  for (const auto& t : d.triangles) {
    for (std::uint32_t v : t) ++d.vertex_triangle_start[v + 1];
  }
  for (std::size_t v = 0; v < tm.n_vertices(); ++v) {
    d.vertex_triangle_start[v + 1] += d.vertex_triangle_start[v];
  }
  d.vertex_triangles.resize(d.vertex_triangle_start.back());
  {
    std::vector<std::uint32_t> fill(d.vertex_triangle_start.begin(),
                                    d.vertex_triangle_start.end() - 1);
    for (std::uint32_t t = 0; t < d.triangles.size(); ++t) {
      for (std::uint32_t v : d.triangles[t]) d.vertex_triangles[fill[v]++] = t;
    }
  }

  d.stats.patches = d.patches.size();
  for (const auto& p : d.patches) d.stats.patches_fitted += p.fitted ? 1 : 0;

  d.build_curves(tm, triangles.edge_flags, triangles.vertex_flags);
  d.stats.curves = d.curves.size();
  for (const auto& c : d.curves) d.stats.closed_curves += c.closed ? 1 : 0;
  d.stats.seconds = fitting_seconds +
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

ReferenceGeometry::~ReferenceGeometry() = default;
ReferenceGeometry::ReferenceGeometry(ReferenceGeometry&&) noexcept = default;
ReferenceGeometry& ReferenceGeometry::operator=(ReferenceGeometry&&) noexcept = default;

std::uint32_t ReferenceGeometry::curve_of_input_edge(OpenMesh::EdgeHandle e) const {
  return e.is_valid() ? d_->edge_curves[static_cast<std::size_t>(e.idx())] : kNoCurve;
}
std::uint32_t ReferenceGeometry::curve_of_input_vertex(OpenMesh::VertexHandle v) const {
  return v.is_valid() ? d_->vertex_curves[static_cast<std::size_t>(v.idx())] : kNoCurve;
}
std::uint32_t ReferenceGeometry::curve_count() const {
  return static_cast<std::uint32_t>(d_->curves.size());
}
bool ReferenceGeometry::curve_is_closed(std::uint32_t curve) const {
  return d_->curves.at(curve).closed;
}
const std::vector<std::uint32_t>& ReferenceGeometry::curve_vertices(std::uint32_t curve) const {
  return d_->curves.at(curve).vertices;
}
std::uint32_t ReferenceGeometry::triangle_count() const {
  return static_cast<std::uint32_t>(d_->triangles.size());
}
const TriangleBvh& ReferenceGeometry::input_triangles() const {
  return *d_->bvh;
}
Eigen::Vector3d ReferenceGeometry::triangle_normal(std::uint32_t t) const {
  if (t >= d_->triangles.size()) throw std::out_of_range("ReferenceGeometry::triangle_normal");
  return d_->triangle_normal(t);
}
Eigen::Vector3d ReferenceGeometry::surrounding_normal(std::uint32_t t) const {
  return sum_around_corners(*d_, t, [&](std::uint32_t u) { return d_->triangle_normal(u); });
}
Eigen::Vector3d ReferenceGeometry::surrounding_area_normal(std::uint32_t t) const {
  return sum_around_corners(*d_, t, [&](std::uint32_t u) {
    const auto& c = d_->triangles[u];
    return Eigen::Vector3d(
        (d_->points[c[1]] - d_->points[c[0]]).cross(d_->points[c[2]] - d_->points[c[0]]));
  });
}
std::span<const Eigen::Vector3d> ReferenceGeometry::input_points() const {
  return d_->points;
}
double ReferenceGeometry::diagonal() const {
  return d_->diagonal;
}
const ReferenceStats& ReferenceGeometry::stats() const {
  return d_->stats;
}

}  // namespace acsmesh
