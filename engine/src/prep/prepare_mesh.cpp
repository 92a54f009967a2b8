// prepare_mesh: the preprocessing pipeline of paper §2 step 1 and §7, in this order:
// weld → clean faces → spatial order (for a face order without locality) → edge table → orient →
// halfedge build → normals → sharp edges → corners.

#include "acsmesh/prepared_mesh.hpp"

#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "acsmesh/input_error.hpp"
#include "prep/prep_internal.hpp"

namespace acsmesh {
namespace {

constexpr const char* kSource = "prepare_mesh";

void check_options(const PrepOptions& o) {
  const auto bad = [](const char* name, double v) {
    throw InputError(InputError::Kind::kInvalidParameter, kSource, name,
                     "out of range: " + std::to_string(v));
  };
  if (!std::isfinite(o.merge_tolerance) || o.merge_tolerance < 0.0 || o.merge_tolerance > 0.1) {
    bad("merge_tolerance", o.merge_tolerance);
  }
  if (!(o.sharp_angle_degrees >= 0.0 && o.sharp_angle_degrees <= 180.0)) {
    bad("sharp_angle_degrees", o.sharp_angle_degrees);
  }
  if (!(o.corner_angle_degrees >= 0.0 && o.corner_angle_degrees <= 180.0)) {
    bad("corner_angle_degrees", o.corner_angle_degrees);
  }
}

}  // namespace

PreparedMesh prepare_mesh(PolygonSoup soup, const PrepOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_options(options);
  PreparedMesh out;
  PrepReport& report = out.report;
  report.repeated_corners_dropped = soup.repeated_corners_dropped;
  if (soup.num_faces() == 0) {
    throw InputError(InputError::Kind::kDegenerate, kSource, "", "the mesh has no faces");
  }
  const double diagonal = prep::referenced_diagonal(soup, kSource);
  const std::vector<std::uint32_t> rep =
      prep::weld_vertices(soup, options.merge_tolerance * diagonal, diagonal, report);
  prep::FlatMesh flat = prep::cleanup_faces(soup, rep, diagonal, report);
  if (flat.num_faces() == 0) {
    throw InputError(InputError::Kind::kDegenerate, kSource, "",
                     "no usable face remains: all " + std::to_string(soup.num_faces()) +
                         " faces are degenerate or duplicates");
  }
  soup = PolygonSoup();  // release the input before the halfedge mesh is allocated
  if (!prep::face_order_has_locality(flat)) {
    prep::order_spatially(flat);
    report.spatially_reordered = true;
  }

  {
    prep::EdgeTable table = prep::build_edge_table(flat);
    std::vector<std::uint8_t> cuts =
        prep::orient_faces(flat, table, options.orient_outward, report);
    prep::build_halfedge_mesh(flat, std::move(table), std::move(cuts), out);
  }
  out.diagonal = diagonal;
  prep::compute_face_normals(flat, out.mesh);
  flat = prep::FlatMesh();
  prep::detect_sharp_edges(out.mesh, options, out.edge_flags, report);
  prep::mark_corners(out.mesh, out.edge_flags, options.corner_angle_degrees, out.vertex_flags);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

namespace {

template <class Mesh>
PolygonSoup soup_of(const Mesh& mesh) {
  PolygonSoup soup;
  soup.points.reserve(mesh.n_vertices());
  for (OpenMesh::VertexHandle v : mesh.vertices()) {
    const OpenMesh::Vec3d& p = mesh.point(v);
    soup.points.emplace_back(p[0], p[1], p[2]);
  }
  soup.face_start.reserve(mesh.n_faces() + 1);
  // Vertex indices stay valid only without deleted vertices: prepared meshes have none.
  for (OpenMesh::FaceHandle f : mesh.faces()) {
    for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f)) {  // from the face's first corner
      soup.corners.push_back(static_cast<std::uint32_t>(mesh.from_vertex_handle(h).idx()));
    }
    soup.face_start.push_back(static_cast<std::uint32_t>(soup.corners.size()));
  }
  return soup;
}

}  // namespace

PolygonSoup to_soup(const PolyMesh& mesh) { return soup_of(mesh); }
PolygonSoup to_soup(const TriMesh& mesh) { return soup_of(mesh); }

}  // namespace acsmesh
