#include "acsmesh/t1_mesh_generator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "acsmesh/parametric_surface.hpp"
#include "mesh/seeded_random.hpp"

namespace acsmesh {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

using Random = SeededRandom;

using Loop = std::vector<std::uint32_t>;
using DirectedEdge = std::pair<std::uint32_t, std::uint32_t>;

// Polygon faces with a directed-edge index, supporting merges across a shared edge.
class FaceSet {
 public:
  std::size_t add(Loop loop) {
    std::size_t id = faces_.size();
    for (std::size_t i = 0; i < loop.size(); ++i) {
      edge_face_[{loop[i], loop[(i + 1) % loop.size()]}] = id;
    }
    faces_.push_back(std::move(loop));
    alive_.push_back(true);
    return id;
  }

  const Loop& loop(std::size_t f) const { return faces_[f]; }
  bool alive(std::size_t f) const { return alive_[f]; }
  std::size_t size() const { return faces_.size(); }

  // Face on the other side of edge i of face f, or npos.
  std::size_t neighbour(std::size_t f, std::size_t i) const {
    const Loop& l = faces_[f];
    auto it = edge_face_.find({l[(i + 1) % l.size()], l[i]});
    return it == edge_face_.end() ? npos : it->second;
  }

  // Merges f and its neighbour across edge i into one polygon when they share only that edge.
  bool merge(std::size_t f, std::size_t i, std::size_t max_degree) {
    std::size_t g = neighbour(f, i);
    if (g == npos || g == f || !alive_[g]) return false;
    const Loop& a = faces_[f];
    const Loop& b = faces_[g];
    if (a.size() + b.size() - 2 > max_degree) return false;
    std::size_t shared = 0;
    for (auto va : a) shared += std::count(b.begin(), b.end(), va);
    if (shared != 2) return false;
    const std::uint32_t x = a[i], y = a[(i + 1) % a.size()];
    // New loop: a from y around to x, then b strictly between x and y.
    Loop merged;
    for (std::size_t k = 0; k < a.size(); ++k) merged.push_back(a[(i + 1 + k) % a.size()]);
    std::size_t bx = static_cast<std::size_t>(std::find(b.begin(), b.end(), x) - b.begin());
    for (std::size_t k = 1; k + 1 < b.size(); ++k) merged.push_back(b[(bx + k) % b.size()]);
    (void)y;
    remove(f);
    remove(g);
    add(std::move(merged));
    return true;
  }

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

 private:
  void remove(std::size_t f) {
    const Loop& l = faces_[f];
    for (std::size_t k = 0; k < l.size(); ++k) edge_face_.erase({l[k], l[(k + 1) % l.size()]});
    alive_[f] = false;
  }

  std::vector<Loop> faces_;
  std::vector<bool> alive_;
  std::map<DirectedEdge, std::size_t> edge_face_;
};

}  // namespace

PolygonSoup generate_t1_mesh(const T1Options& options, T1Stats* stats) {
  if (options.target_vertices < 64 || options.target_vertices > 20'000'000) {
    throw InputError(InputError::Kind::kInvalidParameter, "t1", "target_vertices",
                     "must be in [64, 2e7], got " + std::to_string(options.target_vertices));
  }
  if (!(options.jitter >= 0.0 && options.jitter < 0.5)) {
    throw InputError(InputError::Kind::kInvalidParameter, "t1", "jitter", "must be in [0, 0.5)");
  }
  if (!(options.split_share >= 0 && options.split_share <= 1 && options.merge_share >= 0 &&
        options.merge_share <= 1)) {
    throw InputError(InputError::Kind::kInvalidParameter, "t1", "split_share/merge_share",
                     "must be in [0, 1]");
  }
  const auto surface = make_t1_surface();
  Random random(options.seed);

  // The u circle (mean radius ~0.06) is about three times the v circle (~0.02 to 0.03), so a
  // 3:1 grid gives roughly square cells.
  const std::size_t nv = std::max<std::size_t>(
      4, static_cast<std::size_t>(std::lround(std::sqrt(options.target_vertices / 3.0))));
  const std::size_t nu = std::max<std::size_t>(4, options.target_vertices / nv);
  PolygonSoup soup;
  soup.points.reserve(nu * nv + 2 * options.defects);
  const double du = kTwoPi / static_cast<double>(nu), dv = kTwoPi / static_cast<double>(nv);
  for (std::size_t i = 0; i < nu; ++i) {
    for (std::size_t j = 0; j < nv; ++j) {
      double u = (static_cast<double>(i) + options.jitter * (2 * random.uniform() - 1)) * du;
      double v = (static_cast<double>(j) + options.jitter * (2 * random.uniform() - 1)) * dv;
      soup.points.push_back(surface->point(u, v));
    }
  }
  auto id = [&](std::size_t i, std::size_t j) {
    return static_cast<std::uint32_t>((i % nu) * nv + (j % nv));
  };

  // Quads of the grid (outward: su × sv points out of the torus), some split into triangles
  // along a random diagonal.
  FaceSet faces;
  for (std::size_t i = 0; i < nu; ++i) {
    for (std::size_t j = 0; j < nv; ++j) {
      std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (random.uniform() < options.split_share) {
        if (random.uniform() < 0.5) {
          faces.add({a, b, c});
          faces.add({a, c, d});
        } else {
          faces.add({a, b, d});
          faces.add({b, c, d});
        }
      } else {
        faces.add({a, b, c, d});
      }
    }
  }

  // Random merges across shared edges make pentagons to octagons (quad+tri = 5, quad+quad = 6,
  // hexagon+tri = 7, hexagon+quad = 8).
  const std::size_t merges = static_cast<std::size_t>(options.merge_share * nu * nv);
  std::size_t done = 0;
  for (std::size_t attempt = 0; attempt < 20 * merges && done < merges; ++attempt) {
    std::size_t f = random.below(faces.size());
    if (!faces.alive(f)) continue;
    std::size_t edge = random.below(faces.loop(f).size());
    if (faces.merge(f, edge, 8)) ++done;
  }

  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (faces.alive(f)) soup.add_face(faces.loop(f));
  }

  // Defects that preprocessing must clean: a point duplicated within 1e-13 of an original with
  // a degenerate triangle between them, and exact duplicate faces.
  T1Stats local;
  local.grid_u = nu;
  local.grid_v = nv;
  for (std::size_t k = 0; k < options.defects; ++k) {
    std::uint32_t p = static_cast<std::uint32_t>(random.below(nu * nv));
    std::uint32_t q = id(p / nv + 1, p % nv);
    soup.points.push_back(soup.points[p] + Eigen::Vector3d(1e-13, 0, 0));
    std::uint32_t copy = static_cast<std::uint32_t>(soup.points.size() - 1);
    const std::uint32_t tri[3] = {p, copy, q};
    soup.add_face(tri);
    ++local.duplicate_points;
    ++local.degenerate_faces;
  }
  for (std::size_t k = 0; k < options.defects / 2; ++k) {
    std::size_t f = random.below(soup.num_faces() - options.defects);
    std::vector<std::uint32_t> copy(soup.face(f).begin(), soup.face(f).end());
    soup.add_face(copy);
    ++local.duplicate_faces;
  }
  if (stats) *stats = local;
  return soup;
}

}  // namespace acsmesh
