#include "acsmesh/cube_mesh_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "mesh/seeded_random.hpp"

namespace acsmesh {

namespace {

void check_options(const CubeMeshOptions& o) {
  auto bad = [](const char* field, const std::string& why) {
    throw InputError(InputError::Kind::kInvalidParameter, "cube generator", field, why);
  };
  if (o.cells < 1 || o.cells > 2000) bad("cells", "must be in [1, 2000]");
  if (!(o.jitter >= 0.0 && o.jitter < 0.5)) bad("jitter", "must be in [0, 0.5)");
  if (!(o.merge_share >= 0.0 && o.merge_share <= 1.0)) bad("merge_share", "must be in [0, 1]");
  if (!(std::isfinite(o.side) && o.side > 0.0)) bad("side", "must be finite and > 0");
}

// Lattice points of the cube surface, created on first use so that sides share their edges.
class SurfaceLattice {
 public:
  SurfaceLattice(const CubeMeshOptions& o, PolygonSoup& soup)
      : n_(static_cast<int>(o.cells)), options_(o), soup_(soup), random_(o.seed) {}

  std::uint32_t index(std::array<int, 3> ijk) {
    auto [it, inserted] = ids_.try_emplace(ijk, 0u);
    if (!inserted) return it->second;
    it->second = static_cast<std::uint32_t>(soup_.points.size());
    Eigen::Vector3d p;
    const double cell = options_.side / n_;
    for (int a = 0; a < 3; ++a) {
      double c = ijk[a] * cell - 0.5 * options_.side;
      // Coordinates on the cube's edges and corners stay exact: those are the features.
      if (ijk[a] > 0 && ijk[a] < n_) c += (2.0 * random_.uniform() - 1.0) * options_.jitter * cell;
      p[a] = c;
    }
    soup_.points.push_back(p);
    return it->second;
  }

 private:
  int n_;
  const CubeMeshOptions& options_;
  PolygonSoup& soup_;
  SeededRandom random_;
  std::map<std::array<int, 3>, std::uint32_t> ids_;
};

}  // namespace

PolygonSoup generate_cube_mesh(const CubeMeshOptions& options) {
  check_options(options);
  PolygonSoup soup;
  SurfaceLattice lattice(options, soup);
  SeededRandom merge_random(options.seed ^ 0x9e3779b97f4a7c15ull);
  const int n = static_cast<int>(options.cells);
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const int b = (axis + 1) % 3, c = (axis + 2) % 3;
      auto at = [&](int u, int v) {
        std::array<int, 3> ijk{};
        ijk[axis] = sign > 0 ? n : 0;
        ijk[b] = u;
        ijk[c] = v;
        return lattice.index(ijk);
      };
      // Loops are counter-clockwise in (b, c), whose normal b × c is +axis; -axis sides reverse.
      auto emit = [&](std::vector<std::uint32_t> loop) {
        if (sign < 0) std::reverse(loop.begin() + 1, loop.end());
        soup.add_face(loop);
      };
      for (int v = 0; v < n; ++v) {
        for (int u = 0; u < n;) {
          if (u + 1 < n && merge_random.uniform() < options.merge_share) {
            emit({at(u, v), at(u + 1, v), at(u + 2, v), at(u + 2, v + 1), at(u + 1, v + 1),
                  at(u, v + 1)});
            u += 2;
          } else {
            emit({at(u, v), at(u + 1, v), at(u + 1, v + 1), at(u, v + 1)});
            u += 1;
          }
        }
      }
    }
  }
  return soup;
}

}  // namespace acsmesh
