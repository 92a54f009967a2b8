#pragma once
// MeshSummary: the facts `acsmesh info` prints about a prepared mesh, as text or stable JSON.

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "acsmesh/prepared_mesh.hpp"

namespace acsmesh {

struct MeshSummary {
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::map<std::size_t, std::size_t> faces_by_degree;  // degree -> count
  std::size_t edges = 0;
  std::size_t components = 0;
  std::size_t boundary_loops = 0;
  std::size_t boundary_edges = 0;
  std::size_t sharp_edges = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t corners = 0;
  // Genus of each closed component (components with a boundary are not listed).
  std::vector<long> closed_component_genus;
  std::array<double, 3> bbox_min{0, 0, 0};
  std::array<double, 3> bbox_max{0, 0, 0};
  double diagonal = 0.0;
  PrepReport prep;
};

MeshSummary summarize(const PreparedMesh& prepared);
// JSON with the keys documented in docs/mesh-info.md (stable across versions).
std::string to_json(const MeshSummary& summary, int indent = 2);
std::string to_text(const MeshSummary& summary);

}  // namespace acsmesh
