#pragma once
// Generator of the paper's test model T1 (§5, DESIGN.md §5): an irregular polygonal mesh of the
// elliptic torus with mixed 3- to 8-gons, jittered sampling and a few defects (duplicate
// points, degenerate and duplicate faces) for preprocessing to clean, deterministic per seed.

#include <cstddef>
#include <cstdint>

#include "acsmesh/polygon_soup.hpp"

namespace acsmesh {

struct T1Options {
  std::uint64_t seed = 1;
  std::size_t target_vertices = 23783;  // the paper's T1 after validation
  double jitter = 0.3;                  // parameter jitter as a fraction of a grid cell
  double split_share = 0.36;            // share of quads split into two triangles
  double merge_share = 0.33;            // merges of adjacent faces, per vertex
  std::size_t defects = 8;              // duplicate points with degenerate faces, and duplicates
};

// Counts of what the generator made, so tests can check that preprocessing undoes it.
struct T1Stats {
  std::size_t grid_u = 0, grid_v = 0;
  std::size_t degenerate_faces = 0;
  std::size_t duplicate_points = 0;
  std::size_t duplicate_faces = 0;
};

PolygonSoup generate_t1_mesh(const T1Options& options = {}, T1Stats* stats = nullptr);

}  // namespace acsmesh
