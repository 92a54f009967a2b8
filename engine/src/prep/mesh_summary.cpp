// MeshSummary: topology and geometry facts of a prepared mesh; JSON keys in docs/mesh-info.md.

#include "acsmesh/mesh_summary.hpp"

#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace acsmesh {

MeshSummary summarize(const PreparedMesh& prepared) {
  const PolyMesh& mesh = prepared.mesh;
  MeshSummary s;
  s.vertices = mesh.n_vertices();
  s.faces = mesh.n_faces();
  s.edges = mesh.n_edges();
  s.diagonal = prepared.diagonal;
  s.prep = prepared.report;
  s.non_manifold_edges = prepared.report.non_manifold_edges;
  for (OpenMesh::FaceHandle f : mesh.faces()) ++s.faces_by_degree[mesh.valence(f)];
  for (std::size_t e = 0; e < prepared.edge_flags.size(); ++e) {
    s.boundary_edges += (prepared.edge_flags[e] & kEdgeBoundary) ? 1 : 0;
    s.sharp_edges += (prepared.edge_flags[e] & kEdgeSharp) ? 1 : 0;
  }
  for (std::uint8_t f : prepared.vertex_flags) s.corners += (f & kVertexCorner) ? 1 : 0;

  if (mesh.n_vertices() > 0) {
    OpenMesh::Vec3d lo(std::numeric_limits<double>::infinity());
    OpenMesh::Vec3d hi(-std::numeric_limits<double>::infinity());
    for (OpenMesh::VertexHandle v : mesh.vertices()) {
      lo.minimize(mesh.point(v));
      hi.maximize(mesh.point(v));
    }
    for (int a = 0; a < 3; ++a) {
      s.bbox_min[a] = lo[a];
      s.bbox_max[a] = hi[a];
    }
  }

  // Boundary loops: every boundary halfedge belongs to exactly one loop.
  std::vector<std::uint8_t> seen(mesh.n_halfedges(), 0);
  for (OpenMesh::HalfedgeHandle h : mesh.halfedges()) {
    if (seen[h.idx()] || !mesh.is_boundary(h)) continue;
    ++s.boundary_loops;
    for (OpenMesh::HalfedgeHandle g = h; !seen[g.idx()]; g = mesh.next_halfedge_handle(g)) {
      seen[g.idx()] = 1;
    }
  }

  // Components by face adjacency; χ = V − E + F of the closed ones gives the genus.
  std::vector<int> comp(mesh.n_faces(), -1);
  std::vector<int> vcomp(mesh.n_vertices(), -1);
  std::vector<OpenMesh::FaceHandle> stack;
  for (OpenMesh::FaceHandle seed : mesh.faces()) {
    if (comp[seed.idx()] >= 0) continue;
    const int id = static_cast<int>(s.components++);
    long nv = 0, nh = 0, nf = 0;
    bool closed = true;
    comp[seed.idx()] = id;
    stack.push_back(seed);
    while (!stack.empty()) {
      const OpenMesh::FaceHandle f = stack.back();
      stack.pop_back();
      ++nf;
      for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f)) {
        ++nh;
        const OpenMesh::VertexHandle v = mesh.to_vertex_handle(h);
        if (vcomp[v.idx()] < 0) {
          vcomp[v.idx()] = id;
          ++nv;
        }
        const OpenMesh::FaceHandle g = mesh.opposite_face_handle(h);
        if (!g.is_valid()) {
          closed = false;
        } else if (comp[g.idx()] < 0) {
          comp[g.idx()] = id;
          stack.push_back(g);
        }
      }
    }
    // In a closed component every edge has two face halfedges.
    if (closed) s.closed_component_genus.push_back((2 - (nv - nh / 2 + nf)) / 2);
  }
  return s;
}

std::string to_json(const MeshSummary& s, int indent) {
  nlohmann::ordered_json j;
  j["vertices"] = s.vertices;
  j["faces"] = s.faces;
  j["edges"] = s.edges;
  nlohmann::ordered_json by_degree = nlohmann::ordered_json::object();
  for (const auto& [degree, count] : s.faces_by_degree) by_degree[std::to_string(degree)] = count;
  j["faces_by_degree"] = by_degree;
  j["components"] = s.components;
  j["boundary_loops"] = s.boundary_loops;
  j["boundary_edges"] = s.boundary_edges;
  j["sharp_edges"] = s.sharp_edges;
  j["non_manifold_edges"] = s.non_manifold_edges;
  j["corners"] = s.corners;
  j["closed_component_genus"] = s.closed_component_genus;
  j["bbox"] = {{"min", s.bbox_min}, {"max", s.bbox_max}};
  j["diagonal"] = s.diagonal;
  const PrepReport& p = s.prep;
  j["prep"] = {
      {"repeated_corners_dropped", p.repeated_corners_dropped},
      {"vertices_merged", p.vertices_merged},
      {"unreferenced_vertices_removed", p.unreferenced_vertices_removed},
      {"degenerate_faces_removed", p.degenerate_faces_removed},
      {"duplicate_faces_removed", p.duplicate_faces_removed},
      {"faces_flipped", p.faces_flipped},
      {"non_manifold_edges", p.non_manifold_edges},
      {"non_manifold_vertices_split", p.non_manifold_vertices_split},
      {"orientation_cuts", p.orientation_cuts},
      {"sharp_candidates", p.sharp_candidates},
      {"sharp_parallel_dropped", p.sharp_parallel_dropped},
      {"sharp_isolated_dropped", p.sharp_isolated_dropped},
      {"sharp_completed", p.sharp_completed},
      {"spatially_reordered", p.spatially_reordered},
      {"seconds", p.seconds},
  };
  return j.dump(indent);
}

std::string to_text(const MeshSummary& s) {
  std::ostringstream o;
  o << "vertices            " << s.vertices << "\n"
    << "faces               " << s.faces;
  const char* sep = " (";
  for (const auto& [degree, count] : s.faces_by_degree) {
    o << sep << count << (degree == 3 ? " triangles" : degree == 4 ? " quads" : "");
    if (degree > 4) o << " " << degree << "-gons";
    sep = ", ";
  }
  o << (s.faces_by_degree.empty() ? "" : ")") << "\n"
    << "edges               " << s.edges << "\n"
    << "components          " << s.components << "\n"
    << "boundary loops      " << s.boundary_loops << " (" << s.boundary_edges << " edges)\n"
    << "sharp edges         " << s.sharp_edges << "\n"
    << "non-manifold edges  " << s.non_manifold_edges << "\n"
    << "corners             " << s.corners << "\n"
    << "closed genus        ";
  if (s.closed_component_genus.empty()) o << "none (no closed component)";
  for (std::size_t i = 0; i < s.closed_component_genus.size(); ++i) {
    o << (i ? ", " : "") << s.closed_component_genus[i];
  }
  char box[256];
  std::snprintf(box, sizeof box, "bbox                [%g %g %g] .. [%g %g %g], diagonal %g\n",
                s.bbox_min[0], s.bbox_min[1], s.bbox_min[2], s.bbox_max[0], s.bbox_max[1],
                s.bbox_max[2], s.diagonal);
  o << "\n" << box;
  const PrepReport& p = s.prep;
  o << "repairs             " << p.vertices_merged << " vertices merged, "
    << p.unreferenced_vertices_removed << " unreferenced removed, " << p.repeated_corners_dropped
    << " repeated corners, " << p.degenerate_faces_removed << " degenerate and "
    << p.duplicate_faces_removed << " duplicate faces removed, " << p.faces_flipped
    << " faces flipped\n"
    << "non-manifold        " << p.non_manifold_vertices_split << " vertex copies, "
    << p.orientation_cuts << " orientation cuts\n"
    << "sharp filtering     " << p.sharp_candidates << " candidates, " << p.sharp_parallel_dropped
    << " close parallels and " << p.sharp_isolated_dropped << " isolated dropped, "
    << p.sharp_completed << " completed\n"
    << "face order          "
    << (p.spatially_reordered ? "no locality: renumbered in Z-order" : "kept (local)") << "\n"
    << "prep time           " << p.seconds << " s\n";
  return o.str();
}

}  // namespace acsmesh
