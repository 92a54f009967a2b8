#pragma once
// TEST-ONLY helpers for the prep_* tests: a minimal OFF/OBJ parser (the real readers live in
// engine/src/io; this one reads only "v" and "f" lines of well-formed files), generated
// meshes, and a halfedge consistency check. Not for production use.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "acsmesh/mesh_types.hpp"
#include "acsmesh/polygon_soup.hpp"

namespace acsmesh::testing {

// The same surface with its points and its faces listed in a random order (each face keeps
// its corner cycle and first corner).
inline PolygonSoup shuffled(const PolygonSoup& soup, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint32_t> new_index(soup.points.size());
  std::iota(new_index.begin(), new_index.end(), 0u);
  std::shuffle(new_index.begin(), new_index.end(), rng);
  PolygonSoup out;
  out.points.resize(soup.points.size());
  for (std::size_t v = 0; v < soup.points.size(); ++v) out.points[new_index[v]] = soup.points[v];
  std::vector<std::size_t> faces(soup.num_faces());
  std::iota(faces.begin(), faces.end(), std::size_t{0});
  std::shuffle(faces.begin(), faces.end(), rng);
  for (std::size_t f : faces) {
    std::vector<std::uint32_t> ids;
    for (std::uint32_t v : soup.face(f)) ids.push_back(new_index[v]);
    out.add_face(ids);
  }
  return out;
}

inline std::string data_path(const std::string& name) {
  return std::string(ACSMESH_TEST_DATA_DIR) + "/" + name;
}

// Test-only OFF reader: header, counts, points, "k i0 .. ik-1" faces.
inline PolygonSoup load_off_for_test(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  PolygonSoup soup;
  for (std::size_t i = 0; i < nv; ++i) {
    double x, y, z;
    in >> x >> y >> z;
    soup.points.emplace_back(x, y, z);
  }
  std::vector<std::uint32_t> face;
  for (std::size_t f = 0; f < nf; ++f) {
    std::size_t k = 0;
    in >> k;
    face.resize(k);
    for (auto& v : face) in >> v;
    EXPECT_FALSE(in.fail()) << path << ": face " << f;
    std::string rest;
    std::getline(in, rest);  // colours, if any
    soup.add_face(face);
  }
  return soup;
}

// Test-only OBJ reader: "v x y z" and "f a/b/c ..." (positive 1-based indices only).
inline PolygonSoup load_obj_for_test(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  PolygonSoup soup;
  std::string line, tag, tok;
  std::vector<std::uint32_t> face;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      double x, y, z;
      ls >> x >> y >> z;
      soup.points.emplace_back(x, y, z);
    } else if (tag == "f") {
      face.clear();
      while (ls >> tok) face.push_back(static_cast<std::uint32_t>(std::stoul(tok) - 1));
      soup.add_face(face);
    }
  }
  return soup;
}

// Unit cube [0,1]^3 of 6 outward quads.
inline PolygonSoup make_cube() {
  PolygonSoup s;
  for (int i = 0; i < 8; ++i) s.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const std::uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) s.add_face(f);
  return s;
}

// Torus of n×m quads (radii 2 and 0.7), outward.
inline PolygonSoup make_torus(int n, int m) {
  PolygonSoup s;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m;
      s.points.emplace_back((2 + 0.7 * std::cos(v)) * std::cos(u),
                            (2 + 0.7 * std::cos(v)) * std::sin(u), 0.7 * std::sin(v));
    }
  }
  const auto id = [&](int i, int j) { return std::uint32_t(((i % n) * m) + (j % m)); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const std::uint32_t f[4] = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      s.add_face(f);
    }
  }
  return s;
}

// Six times the signed volume of a closed mesh (positive when outward).
inline double signed_volume6(const PolyMesh& mesh) {
  double vol = 0;
  for (auto f : mesh.faces()) {
    std::vector<OpenMesh::Vec3d> p;
    for (auto v : mesh.fv_range(f)) p.push_back(mesh.point(v));
    for (std::size_t i = 1; i + 1 < p.size(); ++i) vol += OpenMesh::dot(p[0], p[i] % p[i + 1]);
  }
  return vol;
}

// Empty when the halfedge structure is consistent, else the first problem found (PolyMesh or
// TriMesh).
template <typename Mesh>
std::string halfedge_problem(const Mesh& m) {
  for (auto h : m.halfedges()) {
    const auto n = m.next_halfedge_handle(h);
    if (!n.is_valid()) return "halfedge " + std::to_string(h.idx()) + " has no next";
    if (m.prev_halfedge_handle(n) != h) return "prev(next) != h";
    if (m.from_vertex_handle(n) != m.to_vertex_handle(h)) return "next does not start at to";
    if (m.face_handle(n) != m.face_handle(h)) return "next changes face";
    if (m.from_vertex_handle(h) == m.to_vertex_handle(h)) return "loop edge";
  }
  for (auto f : m.faces()) {
    if (m.face_handle(m.halfedge_handle(f)) != f) return "face halfedge elsewhere";
    std::size_t k = 0;
    for (auto h = m.halfedge_handle(f);; h = m.next_halfedge_handle(h)) {
      if (++k > m.n_halfedges()) return "face cycle does not close";
      if (m.next_halfedge_handle(h) == m.halfedge_handle(f)) break;
    }
  }
  std::vector<int> outgoing(m.n_vertices(), 0), boundary_out(m.n_vertices(), 0);
  for (auto h : m.halfedges()) {
    ++outgoing[m.from_vertex_handle(h).idx()];
    if (m.is_boundary(h)) ++boundary_out[m.from_vertex_handle(h).idx()];
  }
  for (auto v : m.vertices()) {
    const auto h = m.halfedge_handle(v);
    if (!h.is_valid() || m.from_vertex_handle(h) != v) return "vertex halfedge not outgoing";
    if (boundary_out[v.idx()] > 1) return "vertex with two boundary gaps (non-manifold)";
    if (boundary_out[v.idx()] == 1 && !m.is_boundary(h)) return "boundary vertex not on boundary";
    int around = 0;
    for (auto g : m.voh_range(v)) {
      (void)g;
      if (++around > outgoing[v.idx()]) break;
    }
    if (around != outgoing[v.idx()]) return "vertex circulator misses halfedges (not one fan)";
  }
  return {};
}

}  // namespace acsmesh::testing
