#pragma once
// PreparedMesh: the polygonal input after preprocessing (paper §2 step 1 and §7), with its
// topological boundary, sharp edges, corners and face normals, and a count of every repair.
// Later stages (metric sources, local surfaces, remeshing) read it and never modify it.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "acsmesh/mesh_types.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh {

struct PrepOptions {
  // Points closer than this (relative to the bounding-box diagonal D) are merged; 0 = exact only.
  double merge_tolerance = 1e-9;
  // Dihedral criterion: an interior edge is a sharp candidate when n0·n1 < cos(angle).
  double sharp_angle_degrees = 60.0;
  // A feature vertex with two feature edges is a corner when the edges turn by more than this
  // (the paper's "angle between adjacent edges smaller than a threshold", cos 0.5 = 120°).
  double corner_angle_degrees = 60.0;
  bool detect_sharp_edges = true;
  bool orient_outward = true;
};

// What preprocessing changed; every count is reported by `acsmesh info`.
struct PrepReport {
  std::size_t repeated_corners_dropped = 0;  // from the reader
  std::size_t vertices_merged = 0;           // duplicate points merged within the tolerance
  std::size_t unreferenced_vertices_removed = 0;
  std::size_t degenerate_faces_removed = 0;     // < 3 distinct vertices or zero area
  std::size_t duplicate_faces_removed = 0;      // same vertex set as an earlier face
  std::size_t faces_flipped = 0;                // re-oriented for consistency or outwardness
  std::size_t non_manifold_edges = 0;           // edges with > 2 faces (kept, cut into boundary)
  std::size_t non_manifold_vertices_split = 0;  // extra vertex copies made to hold the input
  std::size_t orientation_cuts = 0;             // edges cut where no consistent orientation exists
  std::size_t sharp_candidates = 0;             // dihedral test hits before chain filtering
  std::size_t sharp_parallel_dropped = 0;  // beside a feature edge of the same face at < 10°
  std::size_t sharp_isolated_dropped = 0;
  std::size_t sharp_completed = 0;  // edges added to close chains
  // The file's face order had no locality: points and faces were renumbered in Z-order, and INT
  // takes the face sources in a scrambled order (docs/decisions/0007-spatial-order.md).
  bool spatially_reordered = false;
  double seconds = 0.0;
};

enum EdgeFlag : std::uint8_t {
  kEdgeBoundary = 1,     // topological boundary: ≠ 2 incident faces in the input
  kEdgeNonManifold = 2,  // > 2 faces in the input (also kEdgeBoundary)
  kEdgeSharp = 4,        // dihedral criterion after chain filtering
};
enum VertexFlag : std::uint8_t {
  kVertexBoundary = 1,  // on a boundary or sharp edge
  kVertexCorner = 2,    // ≠ 2 feature edges, chain end, or a sharp turn
};

struct PreparedMesh {
  PolyMesh mesh;  // face normals (Newell) set; vertices of non-manifold input split
  std::vector<std::uint8_t> edge_flags;    // per mesh edge index, EdgeFlag bits
  std::vector<std::uint8_t> vertex_flags;  // per mesh vertex index, VertexFlag bits
  // Index of the input point each mesh vertex comes from (after merging), for split vertices.
  std::vector<std::uint32_t> vertex_origin;
  double diagonal = 0.0;  // bounding-box diagonal D
  PrepReport report;

  bool is_feature_edge(OpenMesh::EdgeHandle e) const {
    return (edge_flags[e.idx()] & (kEdgeBoundary | kEdgeSharp)) != 0;
  }
  bool is_corner(OpenMesh::VertexHandle v) const {
    return (vertex_flags[v.idx()] & kVertexCorner) != 0;
  }
};

// Repairs and analyses a soup; throws InputError (kDegenerate) when nothing usable remains.
PreparedMesh prepare_mesh(PolygonSoup soup, const PrepOptions& options = {});

// Converts a prepared mesh back to a soup (polygons kept), e.g. to write it out.
PolygonSoup to_soup(const PolyMesh& mesh);
// The same for a triangle mesh (e.g. a remeshing result); no deleted elements allowed.
PolygonSoup to_soup(const TriMesh& mesh);

}  // namespace acsmesh
