// Consistent orientation on the soup, before any halfedge structure exists (OpenMesh cannot
// even hold two faces that traverse a shared edge in the same direction). A BFS over manifold
// edges fixes each face relative to its component's seed; an edge that contradicts the BFS
// (Möbius-like) becomes an orientation cut. Then each component picks its global sign.

#include <algorithm>

#include <Eigen/Geometry>

#include "prep/prep_internal.hpp"

namespace acsmesh::prep {
namespace {

// Six times the signed volume enclosed by the faces in order[begin, end), relative to o.
double signed_volume6(const FlatMesh& mesh, const std::vector<std::uint32_t>& order,
                      std::size_t begin, std::size_t end, const std::vector<std::uint8_t>& flip) {
  const Eigen::Vector3d o = mesh.points[mesh.corners[mesh.face_start[order[begin]]]];
  double vol = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const std::uint32_t f = order[i];
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    const Eigen::Vector3d p0 = mesh.points[mesh.corners[b]] - o;
    double face_vol = 0.0;
    for (std::uint32_t c = b + 1; c + 1 < e; ++c) {
      const Eigen::Vector3d pa = mesh.points[mesh.corners[c]] - o;
      const Eigen::Vector3d pb = mesh.points[mesh.corners[c + 1]] - o;
      face_vol += p0.dot(pa.cross(pb));
    }
    vol += flip[f] ? -face_vol : face_vol;
  }
  return vol;
}

}  // namespace

std::vector<std::uint8_t> orient_faces(FlatMesh& mesh, EdgeTable& table, bool orient_outward,
                                       PrepReport& report) {
  const std::size_t nf = mesh.num_faces();
  std::vector<std::uint8_t> flip(nf, 0);
  std::vector<std::uint8_t> cut(table.num_edges(), 0);
  std::vector<std::uint32_t> order(nf);  // BFS order; each component is a contiguous range
  std::vector<std::uint8_t> reached(nf, 0);
  std::size_t tail = 0;

  for (std::uint32_t seed = 0; seed < nf; ++seed) {
    if (reached[seed]) continue;
    const std::size_t begin = tail;
    std::size_t head = tail;
    order[tail++] = seed;
    reached[seed] = 1;
    bool closed = true;
    while (head < tail) {
      const std::uint32_t g = order[head++];
      for (std::uint32_t c = mesh.face_start[g]; c < mesh.face_start[g + 1]; ++c) {
        const std::uint32_t e = table.corner_edge[c];
        if (table.count(e) != 2) {
          closed = false;
          continue;
        }
        const std::uint32_t s = table.edge_start[e];
        const std::uint32_t d =
            table.edge_corners[s] == c ? table.edge_corners[s + 1] : table.edge_corners[s];
        const std::uint32_t h = mesh.corner_face[d];
        // Same start vertex = same direction along the edge: one of the two must turn.
        const std::uint8_t want = flip[g] ^ (mesh.corners[c] == mesh.corners[d] ? 1 : 0);
        if (!reached[h]) {
          reached[h] = 1;
          flip[h] = want;
          order[tail++] = h;
        } else if (flip[h] != want) {
          cut[e] = 1;
          closed = false;
        }
      }
    }
    // Global sign: closed surfaces face outward; otherwise keep what most faces had.
    bool invert = false;
    std::size_t flipped = 0;
    for (std::size_t i = begin; i < tail; ++i) flipped += flip[order[i]];
    const double vol =
        orient_outward && closed ? signed_volume6(mesh, order, begin, tail, flip) : 0.0;
    if (vol != 0.0) {
      invert = vol < 0.0;
    } else {
      invert = 2 * flipped > tail - begin;
    }
    if (invert) {
      for (std::size_t i = begin; i < tail; ++i) flip[order[i]] ^= 1;
    }
  }

  // Reverse the flipped faces, keeping each face's first corner: halfedge i of a reversed face
  // of degree k is the old halfedge k-1-i backwards.
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (!flip[f]) continue;
    ++report.faces_flipped;
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    std::reverse(mesh.corners.begin() + b + 1, mesh.corners.begin() + e);
    std::reverse(table.corner_edge.begin() + b, table.corner_edge.begin() + e);
  }
  for (std::uint32_t& c : table.edge_corners) {
    const std::uint32_t f = mesh.corner_face[c];
    if (flip[f]) c = mesh.face_start[f] + mesh.face_start[f + 1] - 1 - c;
  }
  for (std::uint8_t x : cut) report.orientation_cuts += x;
  return cut;
}

}  // namespace acsmesh::prep
