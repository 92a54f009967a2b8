#pragma once
// Internal stages of prepare_mesh (paper §2 step 1, §7), each in its own file. They pass flat
// arrays: preprocessing must run at well under a second per million faces, so no per-face heap
// allocation and no OpenMesh until the connectivity is known to be representable.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "acsmesh/polygon_soup.hpp"
#include "acsmesh/prepared_mesh.hpp"

namespace acsmesh::prep {

inline constexpr std::uint32_t kNone = 0xffffffffu;

// Faces over compact points. Corner c of face f is the halfedge corners[c] -> corners[next(c)].
struct FlatMesh {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::uint32_t> point_origin;  // index in the input soup of each point
  std::vector<std::uint32_t> face_start{0};
  std::vector<std::uint32_t> corners;
  std::vector<std::uint32_t> corner_face;  // filled by build_edge_table
  std::vector<std::uint32_t> next_corner;  // filled by build_edge_table

  std::size_t num_faces() const { return face_start.size() - 1; }
  std::uint32_t next(std::uint32_t c) const { return next_corner[c]; }
  std::uint32_t prev(std::uint32_t c) const {
    const std::uint32_t f = corner_face[c];
    return c == face_start[f] ? face_start[f + 1] - 1 : c - 1;
  }
};

// Undirected edges of a FlatMesh; edge e is used by the corners edge_corners[edge_start[e]..).
struct EdgeTable {
  std::vector<std::uint32_t> corner_edge;
  std::vector<std::uint32_t> edge_start{0};
  std::vector<std::uint32_t> edge_corners;
  std::size_t num_edges() const { return edge_start.size() - 1; }
  std::uint32_t count(std::size_t e) const { return edge_start[e + 1] - edge_start[e]; }
};

// The mesh scales (bounding-box diagonal) the engine's double arithmetic supports.
inline constexpr double kMinDiagonal = 1e-64;
inline constexpr double kMaxDiagonal = 1e64;

// Bounding-box diagonal of the points the faces use; checks indices, finiteness and that the
// diagonal is 0 or within [kMinDiagonal, kMaxDiagonal].
double referenced_diagonal(const PolygonSoup& soup, const char* source);

// Merges points within tolerance (absolute; D is the diagonal) and keeps only referenced points;
// returns for each soup point its representative soup index (kNone if unreferenced).
std::vector<std::uint32_t> weld_vertices(const PolygonSoup& soup, double tolerance, double diagonal,
                                         PrepReport& report);

// Builds the faces over representatives, dropping repeats, degenerate and duplicate faces, and
// compacts the points to those still used.
FlatMesh cleanup_faces(const PolygonSoup& soup, const std::vector<std::uint32_t>& representative,
                       double diagonal, PrepReport& report);

// Whether most consecutive faces of the mesh are neighbours (spatial_order.cpp).
bool face_order_has_locality(const FlatMesh& mesh);

// Renumbers points and faces in Z-order of their positions (centroids for faces): neighbours
// end up close in memory, and the order depends on the geometry only, not on the file's order
// (spatial_order.cpp). Each face keeps its corners' cycle and first corner.
void order_spatially(FlatMesh& mesh);

// Groups the halfedges by undirected edge (deterministic, O(corners)); fills corner_face.
EdgeTable build_edge_table(FlatMesh& mesh);

// Orients every edge-connected component consistently and reverses faces in place; returns
// per edge whether it is an orientation cut. Updates table for the reversed faces.
std::vector<std::uint8_t> orient_faces(FlatMesh& mesh, EdgeTable& table, bool orient_outward,
                                       PrepReport& report);

// Builds the halfedge mesh; every face is kept, non-manifold and cut edges become boundary.
// Takes the edge table and the cuts to free them once the edges are paired, before the mesh's
// arrays are allocated (on bunny_loop2 the table's 33 MB were preparation's memory peak).
void build_halfedge_mesh(const FlatMesh& flat, EdgeTable table,
                         std::vector<std::uint8_t> orientation_cut, PreparedMesh& out);

// Newell normals of the (oriented) flat faces into the mesh's face normal property, whose faces
// are the flat faces in order (unit or zero).
void compute_face_normals(const FlatMesh& flat, PolyMesh& mesh);

// Dihedral sharp edges with chain filtering, from the mesh's face normals; sets kEdgeSharp.
void detect_sharp_edges(const PolyMesh& mesh, const PrepOptions& options,
                        std::vector<std::uint8_t>& edge_flags, PrepReport& report);

// Flags feature vertices and corners from the feature edges.
void mark_corners(const PolyMesh& mesh, const std::vector<std::uint8_t>& edge_flags,
                  double corner_angle_degrees, std::vector<std::uint8_t>& vertex_flags);

// Newell vector (twice the area times the unit normal) of a polygon given by point indices.
template <typename Range>
Eigen::Vector3d newell(const std::vector<Eigen::Vector3d>& points, const Range& ids) {
  const std::size_t k = ids.size();
  // Relative to the first point for accuracy far from the origin.
  const Eigen::Vector3d o = points[ids[0]];
  if (k == 3) return (points[ids[1]] - o).cross(points[ids[2]] - o);  // the same, cheaper
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector3d a = points[ids[i]] - o;
    const Eigen::Vector3d b = points[ids[(i + 1) % k]] - o;
    n.x() += (a.y() - b.y()) * (a.z() + b.z());
    n.y() += (a.z() - b.z()) * (a.x() + b.x());
    n.z() += (a.x() - b.x()) * (a.y() + b.y());
  }
  return n;
}

}  // namespace acsmesh::prep
