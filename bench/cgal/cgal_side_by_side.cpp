// acsmesh beside CGAL's isotropic_remeshing on one mesh, in the same process and run: acsmesh's
// whole pipeline first (its output triangle count is the target), then CGAL at the edge length
// that gives about that many triangles, with the same edges protected (acsmesh's boundary and
// sharp edges, split to the target length first as CGAL requires). Both results are measured
// by the same code (exact two-sided Hausdorff, angles): the time ratio acsmesh / CGAL and both
// meshes' Hausdorff, min angle and share of angles below 30°.
// Usage: bench_cgal_side_by_side [--hausdorff TOL] [--threads N] [--iterations N] FILE
// Built only with -DACSMESH_BUILD_CGAL_BENCH=ON (needs Debian's libcgal-dev).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "acsmesh/malloc_arenas.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_triangulation.hpp"
#include "acsmesh/quality_report.hpp"
#include "acsmesh/remesh_pipeline.hpp"
#include "acsmesh/transparent_huge_pages.hpp"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Surface = CGAL::Surface_mesh<Kernel::Point_3>;
namespace pmp = CGAL::Polygon_mesh_processing;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The triangulated input as a CGAL surface, with its feature edges marked constrained.
Surface to_surface(const acsmesh::TriangulatedMesh& t,
                   Surface::Property_map<Surface::Edge_index, bool>& constrained) {
  Surface s;
  std::vector<Surface::Vertex_index> v;
  v.reserve(t.mesh.n_vertices());
  for (auto vh : t.mesh.vertices()) {
    const auto& p = t.mesh.point(vh);
    v.push_back(s.add_vertex(Kernel::Point_3(p[0], p[1], p[2])));
  }
  for (auto fh : t.mesh.faces()) {
    std::array<Surface::Vertex_index, 3> c;
    int k = 0;
    for (auto fv : t.mesh.fv_range(fh)) c[k++] = v[fv.idx()];
    s.add_face(c[0], c[1], c[2]);
  }
  constrained = s.add_property_map<Surface::Edge_index, bool>("e:constrained", false).first;
  for (auto eh : t.mesh.edges()) {
    if (t.edge_flags[eh.idx()] == 0 && !t.mesh.is_boundary(eh)) continue;
    const auto heh = t.mesh.halfedge_handle(eh, 0);
    const auto a = v[t.mesh.from_vertex_handle(heh).idx()];
    const auto b = v[t.mesh.to_vertex_handle(heh).idx()];
    const auto h = s.halfedge(a, b);
    if (h != Surface::null_halfedge()) constrained[s.edge(h)] = true;
  }
  return s;
}

acsmesh::TriMesh to_trimesh(const Surface& s) {
  acsmesh::TriMesh m;
  std::vector<acsmesh::TriMesh::VertexHandle> v(s.num_vertices() + s.number_of_removed_vertices());
  for (auto vi : s.vertices()) {
    const auto& p = s.point(vi);
    v[vi.idx()] = m.add_vertex(acsmesh::TriMesh::Point(p.x(), p.y(), p.z()));
  }
  for (auto f : s.faces()) {
    std::vector<acsmesh::TriMesh::VertexHandle> c;
    for (auto vi : s.vertices_around_face(s.halfedge(f))) c.push_back(v[vi.idx()]);
    m.add_face(c);
  }
  return m;
}

double area(const acsmesh::TriMesh& m) {
  double a = 0;
  for (auto f : m.faces()) {
    auto it = m.cfv_begin(f);
    const auto p0 = m.point(*it++), p1 = m.point(*it++), p2 = m.point(*it);
    a += 0.5 * ((p1 - p0) % (p2 - p0)).norm();
  }
  return a;
}

struct CgalRun {
  Surface mesh;
  double seconds = 0;
  double edge = 0;
};

CgalRun run_cgal(const acsmesh::TriangulatedMesh& input, double edge, unsigned iterations) {
  CgalRun r;
  r.edge = edge;
  Surface::Property_map<Surface::Edge_index, bool> constrained;
  r.mesh = to_surface(input, constrained);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Surface::Edge_index> features;
  for (auto e : r.mesh.edges()) {
    if (constrained[e]) features.push_back(e);
  }
  pmp::split_long_edges(features, edge, r.mesh,
                        CGAL::parameters::edge_is_constrained_map(constrained));
  pmp::isotropic_remeshing(faces(r.mesh), edge, r.mesh,
                           CGAL::parameters::number_of_iterations(iterations)
                               .edge_is_constrained_map(constrained)
                               .protect_constraints(true));
  r.seconds = seconds_since(t0);
  r.mesh.collect_garbage();
  return r;
}

void print_row(const char* who, double seconds, const acsmesh::QualityReport& q) {
  std::printf(
      "  %-8s %8.3f s  %8zu triangles  Hausdorff %.3f %% of D  min angle %5.2f°  "
      "angles < 30°: %5.2f %%\n",
      who, seconds, q.triangles, 100.0 * q.hausdorff, q.min_angle_degrees,
      100.0 * q.share_angles_below_30);
}

}  // namespace

int main(int argc, char** argv) {
  // As the CLI runs the pipeline (acsmesh/transparent_huge_pages.hpp, malloc_arenas.hpp).
  acsmesh::restart_with_transparent_huge_pages(argv);
  acsmesh::use_one_malloc_arena();
  CLI::App app{"acsmesh beside CGAL isotropic_remeshing at the same triangle count"};
  std::string file;
  acsmesh::PipelineParameters p;
  unsigned iterations = 5;
  app.add_option("file", file, "Mesh file")->required();
  app.add_option("--hausdorff", p.hausdorff, "acsmesh's tolerance relative to D (0 = off)");
  app.add_option("--threads", p.threads, "acsmesh's worker threads (0 = all)");
  app.add_option("--iterations", iterations, "CGAL remeshing iterations")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  acsmesh::PolygonSoup soup = acsmesh::read_mesh_file(file);
  acsmesh::PipelineOutput ours = acsmesh::run_remesh_pipeline(soup, p);
  double ours_seconds = 0;
  for (const auto& [stage, s] : ours.outcome.quality.stage_seconds) {
    if (stage != "quality") ours_seconds += s;
  }
  const std::size_t target = ours.outcome.result.mesh.n_faces();

  acsmesh::PrepOptions po;
  po.sharp_angle_degrees = p.sharp_angle_degrees;
  const acsmesh::TriangulatedMesh input =
      acsmesh::triangulate_polygons(acsmesh::prepare_mesh(std::move(soup), po));
  // Equilateral triangles of edge L cover √3/4·L² each; one correction run if the count is off
  // by more than 10 % (only the final run is timed and reported).
  double edge = std::sqrt(4.0 * area(input.mesh) / (std::sqrt(3.0) * static_cast<double>(target)));
  CgalRun cgal = run_cgal(input, edge, iterations);
  const double ratio = static_cast<double>(cgal.mesh.number_of_faces()) / target;
  if (std::abs(ratio - 1.0) > 0.1) cgal = run_cgal(input, edge * std::sqrt(ratio), iterations);

  const acsmesh::TriMesh cgal_tri = to_trimesh(cgal.mesh);
  acsmesh::QualityOptions qo;
  const acsmesh::QualityReport cq = acsmesh::measure_quality(cgal_tri, input.mesh, nullptr, qo);
  const std::size_t protected_edges =
      input.edge_flags.size() -
      static_cast<std::size_t>(std::count(input.edge_flags.begin(), input.edge_flags.end(), 0));
  std::printf(
      "%s: %zu input faces; acsmesh (hausdorff %g·D, %d threads) then CGAL 5.5 "
      "isotropic_remeshing (%u iterations, target edge %.4g, %zu feature edges "
      "protected)\n",
      file.c_str(), ours.input.faces, p.hausdorff, p.threads, iterations, cgal.edge,
      protected_edges);
  print_row("acsmesh", ours_seconds, ours.outcome.quality);
  print_row("CGAL", cgal.seconds, cq);
  std::printf("  time acsmesh / CGAL = %.2f (aim <= 0.5)\n", ours_seconds / cgal.seconds);
  return 0;
}
