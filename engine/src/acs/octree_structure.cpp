// Octree structure: root grid, point location by integer descent, nodes, balanced splits and
// the per-leaf subdivision tables that make interpolation continuous across hanging nodes.

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "acsmesh/input_error.hpp"
#include "octree_data.hpp"

namespace acsmesh::acs {

namespace {

// Root cells per axis: near-cubic cells, about p.root_cells of them, each count in [1, 32].
// Axes pinned at a bound are taken out and the cell edge is recomputed from the others.
std::array<int, 3> root_grid_for(const Eigen::Vector3d& e, int target) {
  std::array<int, 3> n{0, 0, 0};
  std::array<bool, 3> pinned{false, false, false};
  for (int iter = 0; iter < 4; ++iter) {
    double vol = 1.0;
    double fixed = 1.0;
    int free_axes = 0;
    for (int k = 0; k < 3; ++k) {
      if (pinned[k]) {
        fixed *= n[k];
      } else {
        vol *= e(k);
        ++free_axes;
      }
    }
    if (free_axes == 0) break;
    const double cells = std::max(1.0, target / fixed);
    const double edge = std::pow(vol / cells, 1.0 / free_axes);
    bool changed = false;
    for (int k = 0; k < 3; ++k) {
      if (pinned[k]) continue;
      const double want = e(k) / edge;
      n[k] = static_cast<int>(std::clamp(std::lround(want), 1L, long{kMaxRootsPerAxis}));
      if (want < 1.0 || want > kMaxRootsPerAxis) {
        pinned[k] = true;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return n;
}

double weight(int a, int corner_bit) {
  // Weight of corner bit (0 or 1) at virtual-grid coordinate a (0, 1 or 2) along one axis.
  if (a == 1) return 0.5;
  return (a == 2) == (corner_bit == 1) ? 1.0 : 0.0;
}

}  // namespace

void OctreeData::init(const Eigen::AlignedBox3d& inflated_box, const ControlSpaceParameters& p,
                      const std::array<int, 3>* grid) {
  params = p;
  box = inflated_box;
  const Eigen::Vector3d e = box.sizes();
  roots = grid ? *grid : root_grid_for(e, p.root_cells);
  for (int k = 0; k < 3; ++k) {
    extent[k] = static_cast<std::uint32_t>(roots[k]) << kMaxLevels;
    unit(k) = e(k) / extent[k];
  }
  cells.clear();
  child.clear();
  subdiv.clear();
  t.clear();
  key.clear();
  hmin.clear();
  hmax.clear();
  index.clear();
  const Eigen::Matrix3d tmax = p.h_max * Eigen::Matrix3d::Identity();
  const std::uint32_t s = cell_size(0);
  for (int z = 0; z <= roots[2]; ++z) {
    for (int y = 0; y <= roots[1]; ++y) {
      for (int x = 0; x <= roots[0]; ++x) {
        add_node(pack_key(x * s, y * s, z * s), tmax);
      }
    }
  }
  for (int z = 0; z < roots[2]; ++z) {
    for (int y = 0; y < roots[1]; ++y) {
      for (int x = 0; x < roots[0]; ++x) {
        Cell c;
        c.origin = {x * s, y * s, z * s};
        for (int i = 0; i < 8; ++i) {
          c.corner[i] = node_at(c.origin[0] + (i & 1) * s, c.origin[1] + ((i >> 1) & 1) * s,
                                c.origin[2] + ((i >> 2) & 1) * s);
        }
        push_cell(c);
      }
    }
  }
}

std::int32_t OctreeData::locate(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
  int level = 0;
  return descend(root_of(x, y, z), level, x, y, z, nullptr);
}

Eigen::Vector3d OctreeData::to_lattice(const Eigen::Vector3d& p) const {
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    const double v = (p(k) - box.min()(k)) / unit(k);
    // NaN falls to 0 as well (std::clamp would keep it).
    g(k) = v > 0.0 ? (v < extent[k] ? v : static_cast<double>(extent[k])) : 0.0;
  }
  return g;
}

std::int32_t OctreeData::locate(const Eigen::Vector3d& g) const {
  std::uint32_t q[3];
  for (int k = 0; k < 3; ++k) {
    const auto v = static_cast<std::uint32_t>(g(k));
    q[k] = v < extent[k] ? v : extent[k] - 1;
  }
  return locate(q[0], q[1], q[2]);
}

Eigen::Vector3d OctreeData::position(std::uint64_t k) const {
  const Lattice l = unpack_key(k);
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    // The far face is pinned to the box exactly so that clamped queries land on nodes.
    p(i) = l[i] == extent[i] ? box.max()(i) : box.min()(i) + l[i] * unit(i);
  }
  return p;
}

std::int32_t OctreeData::node_at(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
  return index.find(pack_key(x, y, z));
}

std::int32_t OctreeData::add_node(std::uint64_t k, const Eigen::Matrix3d& value) {
  const auto n = static_cast<std::int32_t>(t.size());
  t.push_back(value);
  key.push_back(k);
  hmin.push_back(0.0);
  hmax.push_back(0.0);
  index.insert(k, n);
  set_node(n, value);
  return n;
}

void OctreeData::set_node(std::int32_t n, const Eigen::Matrix3d& value) {
  t[n] = value;
  if (value(0, 1) == 0.0 && value(0, 2) == 0.0 && value(1, 2) == 0.0) {
    const Eigen::Vector3d d = value.diagonal();
    hmin[n] = d.minCoeff();
    hmax[n] = d.maxCoeff();
    return;
  }
  // Closed form (5× cheaper than the iterative solver); only extremes are needed, as filters
  // and heap keys, where its ~1e-12 relative error is immaterial.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(value, Eigen::EigenvaluesOnly);
  hmin[n] = es.eigenvalues()(0);
  hmax[n] = es.eigenvalues()(2);
}

Eigen::Matrix3d OctreeData::value_in_leaf(std::int32_t leaf, const Eigen::Vector3d& g) const {
  const Cell& c = cells[leaf];
  const double s = cell_size(c.level);
  double u[3];
  for (int k = 0; k < 3; ++k) u[k] = std::clamp((g(k) - c.origin[k]) / s, 0.0, 1.0);
  const double x0 = 1.0 - u[0], y0 = 1.0 - u[1], z0 = 1.0 - u[2];
  const std::array<double, 8> w{x0 * y0 * z0,     u[0] * y0 * z0,    x0 * u[1] * z0,
                                u[0] * u[1] * z0, x0 * y0 * u[2],    u[0] * y0 * u[2],
                                x0 * u[1] * u[2], u[0] * u[1] * u[2]};
  Eigen::Matrix3d r = w[0] * t[c.corner[0]];
  for (int i = 1; i < 8; ++i) r.noalias() += w[i] * t[c.corner[i]];
  if (c.sub < 0) return r;
  // Virtual subdivision, written as a correction of the leaf's own trilinear value: with every
  // octant corner derived, the octant's trilinear blend reproduces it exactly, so only the real
  // nodes at child positions add w_i·(T_real − T_derived). Same field as stencil_in_leaf.
  int o[3];
  double v[3];
  for (int k = 0; k < 3; ++k) {
    o[k] = u[k] >= 0.5 ? 1 : 0;
    v[k] = std::clamp(2.0 * u[k] - o[k], 0.0, 1.0);
  }
  const Subdivision& sd = subdiv[c.sub];
  for (int i = 0; i < 8; ++i) {
    const int a[3] = {o[0] + (i & 1), o[1] + ((i >> 1) & 1), o[2] + ((i >> 2) & 1)};
    if (((a[0] | a[1] | a[2]) & 1) == 0) continue;  // a leaf corner: real and not derived
    const std::int32_t n = sd[a[0] + 3 * a[1] + 9 * a[2]];
    if (n < 0) continue;
    double wi = 1.0;
    for (int k = 0; k < 3; ++k) wi *= ((i >> k) & 1) ? v[k] : 1.0 - v[k];
    if (wi == 0.0) continue;
    // Derived value: mean of the leaf corners whose bit matches a (a = 1: both bits).
    Eigen::Matrix3d dv = Eigen::Matrix3d::Zero();
    int m = 0;
    for (int j = 0; j < 8; ++j) {
      bool use = true;
      for (int k = 0; k < 3; ++k) use = use && (a[k] == 1 || (a[k] == 2) == (((j >> k) & 1) == 1));
      if (!use) continue;
      dv += t[c.corner[j]];
      ++m;
    }
    // m is 2, 4 or 8, so the multiply is exact (same bits as dv / m, without 9 divisions).
    r.noalias() += wi * (t[n] - dv * (1.0 / m));
  }
  return r;
}

void OctreeData::stencil_in_leaf(std::int32_t leaf, const Eigen::Vector3d& g,
                                 std::array<Eigen::Matrix3d, 8>& values,
                                 std::array<double, 8>& weights) const {
  const Cell& c = cells[leaf];
  const double s = cell_size(c.level);
  double u[3];
  for (int k = 0; k < 3; ++k) u[k] = std::clamp((g(k) - c.origin[k]) / s, 0.0, 1.0);
  if (c.sub < 0) {
    for (int i = 0; i < 8; ++i) {
      values[i] = t[c.corner[i]];
      double w = 1.0;
      for (int k = 0; k < 3; ++k) w *= ((i >> k) & 1) ? u[k] : 1.0 - u[k];
      weights[i] = w;
    }
    return;
  }
  // Virtual subdivision: octant o, local coordinates v in [0, 1].
  int o[3];
  double v[3];
  for (int k = 0; k < 3; ++k) {
    o[k] = u[k] >= 0.5 ? 1 : 0;
    v[k] = std::clamp(2.0 * u[k] - o[k], 0.0, 1.0);
  }
  const Subdivision& sd = subdiv[c.sub];
  for (int i = 0; i < 8; ++i) {
    const int a = o[0] + (i & 1), b = o[1] + ((i >> 1) & 1), cc = o[2] + ((i >> 2) & 1);
    const std::int32_t n = sd[a + 3 * b + 9 * cc];
    if (n >= 0) {
      values[i] = t[n];
    } else {
      Eigen::Matrix3d d = Eigen::Matrix3d::Zero();
      for (int j = 0; j < 8; ++j) {
        const double w = weight(a, j & 1) * weight(b, (j >> 1) & 1) * weight(cc, (j >> 2) & 1);
        if (w != 0.0) d.noalias() += w * t[c.corner[j]];
      }
      values[i] = d;
    }
    double w = 1.0;
    for (int k = 0; k < 3; ++k) w *= ((i >> k) & 1) ? v[k] : 1.0 - v[k];
    weights[i] = w;
  }
}

std::int32_t OctreeData::neighbour_leaf(std::int32_t c, int dx, int dy, int dz) const {
  const Cell& cell = cells[c];
  const std::uint32_t s = cell_size(cell.level);
  const int d[3] = {dx, dy, dz};
  std::uint32_t q[3];
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t o = cell.origin[k];
    if (d[k] < 0) {
      if (o == 0) return -1;
      q[k] = o - 1;
    } else if (d[k] > 0) {
      if (o + s >= extent[k]) return -1;
      q[k] = o + s;
    } else {
      q[k] = o;
    }
  }
  return locate(q[0], q[1], q[2]);
}

void OctreeData::refresh_subdivision(std::int32_t leaf) {
  Cell& c = cells[leaf];
  if (c.first_child >= 0 || c.level >= kMaxLevels) return;
  const std::uint32_t h = cell_size(c.level) / 2;
  Subdivision sd;
  bool any = false;
  for (int cc = 0; cc < 3; ++cc) {
    for (int b = 0; b < 3; ++b) {
      for (int a = 0; a < 3; ++a) {
        const int i = a + 3 * b + 9 * cc;
        if ((a | b | cc) & 1) {
          // The centre (1,1,1) can never be real; looking it up is harmless.
          sd[i] = node_at(c.origin[0] + a * h, c.origin[1] + b * h, c.origin[2] + cc * h);
          any = any || sd[i] >= 0;
        } else {
          sd[i] = c.corner[(a / 2) | ((b / 2) << 1) | ((cc / 2) << 2)];
        }
      }
    }
  }
  store_subdivision(leaf, sd, any);
}

void OctreeData::store_subdivision(std::int32_t leaf, const Subdivision& sd, bool any) {
  Cell& c = cells[leaf];
  if (!any) {
    c.sub = -1;  // the old table (if any) stays as garbage; serialization rebuilds compactly
    return;
  }
  if (c.sub < 0) {
    c.sub = static_cast<std::int32_t>(subdiv.size());
    subdiv.push_back(sd);
  } else {
    subdiv[c.sub] = sd;
  }
}

void OctreeData::share_split_points(std::int32_t nb, int dx, int dy, int dz,
                                    const std::array<std::int32_t, 27>& split_points) {
  const Cell& c = cells[nb];
  if (c.first_child >= 0 || c.level >= kMaxLevels) return;  // as refresh_subdivision
  Subdivision sd;
  if (c.sub >= 0) {
    sd = subdiv[c.sub];
  } else {
    // No real node at a child position yet: corners at the even points, -1 elsewhere.
    for (int i = 0; i < 27; ++i) {
      const int a = i % 3, b = (i / 3) % 3, cc = i / 9;
      sd[i] = ((a | b | cc) & 1) ? -1 : c.corner[(a / 2) | ((b / 2) << 1) | ((cc / 2) << 2)];
    }
  }
  // Along an axis where nb lies beyond the split leaf (d = +1) its side 0 is the split leaf's
  // side 2 (and the reverse for d = −1); along d = 0 the grids coincide.
  const int d[3] = {dx, dy, dz};
  int lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = d[k] < 0 ? 2 : 0;
    hi[k] = d[k] > 0 ? 0 : 2;
  }
  for (int cc = lo[2]; cc <= hi[2]; ++cc) {
    for (int b = lo[1]; b <= hi[1]; ++b) {
      for (int a = lo[0]; a <= hi[0]; ++a) {
        const int from = (a + 2 * d[0]) + 3 * (b + 2 * d[1]) + 9 * (cc + 2 * d[2]);
        sd[a + 3 * b + 9 * cc] = split_points[from];
      }
    }
  }
  bool any = false;
  for (int i = 0; i < 27; ++i) {
    const int a = i % 3, b = (i / 3) % 3, cc = i / 9;
    if (((a | b | cc) & 1) && sd[i] >= 0) any = true;
  }
  store_subdivision(nb, sd, any);
}

std::size_t OctreeData::split(std::int32_t leaf, std::vector<std::int32_t>* created,
                              const std::function<void(std::int32_t)>* on_split) {
  // A batch of fine sources can split (with 2:1 balance) hundreds of cells per source; the cap
  // stops it at a cell boundary, before this split changes anything.
  if (max_cells > 0 && cells.size() + 8 > max_cells) {
    throw InputError(InputError::Kind::kTooLarge, "control space", "max_cells",
                     "refining needs more than " + std::to_string(max_cells) + " cells");
  }
  std::size_t count = 0;
  const int level = cells[leaf].level;
  // 2:1 balance: every leaf touching this one must be at least at its level first.
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        for (std::int32_t nb = neighbour_leaf(leaf, dx, dy, dz); nb >= 0 && cells[nb].level < level;
             nb = neighbour_leaf(leaf, dx, dy, dz)) {
          count += split(nb, created, on_split);
        }
      }
    }
  }

  const Cell parent = cells[leaf];
  const std::uint32_t h = cell_size(level) / 2;
  std::array<std::int32_t, 27> pts;
  std::array<Eigen::Matrix3d, 27> vals;
  for (int cc = 0; cc < 3; ++cc) {
    for (int b = 0; b < 3; ++b) {
      for (int a = 0; a < 3; ++a) {
        const int i = a + 3 * b + 9 * cc;
        const std::uint32_t x = parent.origin[0] + a * h, y = parent.origin[1] + b * h,
                            z = parent.origin[2] + cc * h;
        pts[i] = node_at(x, y, z);
        if (pts[i] < 0) vals[i] = value_in_leaf(leaf, Eigen::Vector3d(x, y, z));
      }
    }
  }
  for (int cc = 0; cc < 3; ++cc) {
    for (int b = 0; b < 3; ++b) {
      for (int a = 0; a < 3; ++a) {
        const int i = a + 3 * b + 9 * cc;
        if (pts[i] >= 0) continue;
        pts[i] = add_node(
            pack_key(parent.origin[0] + a * h, parent.origin[1] + b * h, parent.origin[2] + cc * h),
            vals[i]);
        if (created) created->push_back(pts[i]);
      }
    }
  }
  const auto first = static_cast<std::int32_t>(cells.size());
  for (int o = 0; o < 8; ++o) {
    Cell ch;
    const int ox = o & 1, oy = (o >> 1) & 1, oz = (o >> 2) & 1;
    ch.origin = {parent.origin[0] + ox * h, parent.origin[1] + oy * h, parent.origin[2] + oz * h};
    ch.level = static_cast<std::uint8_t>(level + 1);
    for (int j = 0; j < 8; ++j) {
      const int a = ox + (j & 1), b = oy + ((j >> 1) & 1), cc = oz + ((j >> 2) & 1);
      ch.corner[j] = pts[a + 3 * b + 9 * cc];
    }
    push_cell(ch);
  }
  set_children(leaf, first);
  cells[leaf].sub = -1;
  // Same-level leaves touching the split one now see real nodes at their child positions,
  // on the shared face or edge (a leaf sharing only a corner gains none).
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int axes = (dx != 0) + (dy != 0) + (dz != 0);
        if (axes == 0 || axes == 3) continue;
        const std::int32_t nb = neighbour_leaf(leaf, dx, dy, dz);
        if (nb >= 0 && cells[nb].level == level) share_split_points(nb, dx, dy, dz, pts);
      }
    }
  }
  ++count;
  if (on_split) (*on_split)(leaf);
  return count;
}

void OctreeData::split_raw(std::int32_t leaf, const Eigen::Matrix3d& value) {
  const Cell parent = cells[leaf];
  const std::uint32_t h = cell_size(parent.level) / 2;
  std::array<std::int32_t, 27> pts;
  for (int cc = 0; cc < 3; ++cc) {
    for (int b = 0; b < 3; ++b) {
      for (int a = 0; a < 3; ++a) {
        const std::uint32_t x = parent.origin[0] + a * h, y = parent.origin[1] + b * h,
                            z = parent.origin[2] + cc * h;
        std::int32_t n = node_at(x, y, z);
        if (n < 0) n = add_node(pack_key(x, y, z), value);
        pts[a + 3 * b + 9 * cc] = n;
      }
    }
  }
  const auto first = static_cast<std::int32_t>(cells.size());
  for (int o = 0; o < 8; ++o) {
    Cell ch;
    const int ox = o & 1, oy = (o >> 1) & 1, oz = (o >> 2) & 1;
    ch.origin = {parent.origin[0] + ox * h, parent.origin[1] + oy * h, parent.origin[2] + oz * h};
    ch.level = static_cast<std::uint8_t>(parent.level + 1);
    for (int j = 0; j < 8; ++j) {
      ch.corner[j] = pts[(ox + (j & 1)) + 3 * (oy + ((j >> 1) & 1)) + 9 * (oz + ((j >> 2) & 1))];
    }
    push_cell(ch);
  }
  set_children(leaf, first);
}

bool OctreeData::balanced() const {
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].first_child >= 0) continue;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const std::int32_t nb = neighbour_leaf(static_cast<std::int32_t>(c), dx, dy, dz);
          if (nb >= 0 && cells[nb].level + 1 < cells[c].level) return false;
        }
      }
    }
  }
  return true;
}

int OctreeData::neighbours(std::int32_t n, std::array<std::int32_t, 6>& out, bool* hanging) const {
  const Lattice l = unpack_key(key[n]);
  std::array<std::uint32_t, 6> dist;
  dist.fill(~0u);
  std::array<std::int32_t, 6> best;
  best.fill(-1);
  if (hanging) *hanging = false;
  for (int o = 0; o < 8; ++o) {
    std::uint32_t q[3];
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const bool up = (o >> k) & 1;
      if (up) {
        inside = inside && l[k] < extent[k];
        q[k] = l[k];
      } else {
        inside = inside && l[k] > 0;
        q[k] = l[k] - 1;
      }
    }
    if (!inside) continue;
    const std::int32_t leaf = locate(q[0], q[1], q[2]);
    const Cell& c = cells[leaf];
    if (hanging && c.sub >= 0) *hanging = true;
    const std::uint32_t s = cell_size(c.level);
    int corner = 0;
    bool is_corner = true;
    for (int k = 0; k < 3; ++k) {
      if (l[k] == c.origin[k] + s) {
        corner |= 1 << k;
      } else if (l[k] != c.origin[k]) {
        is_corner = false;
      }
    }
    if (!is_corner) continue;  // a hanging node of this leaf: the finer leaves carry its edges
    for (int k = 0; k < 3; ++k) {
      const bool at_max = (corner >> k) & 1;
      const int slot = 2 * k + (at_max ? 0 : 1);  // slot 2k: towards -k, 2k+1: towards +k
      std::int32_t m = -1;
      if (c.sub >= 0) {
        int a[3];
        for (int j = 0; j < 3; ++j) a[j] = ((corner >> j) & 1) * 2;
        a[k] = 1;
        m = subdiv[c.sub][a[0] + 3 * a[1] + 9 * a[2]];
      }
      const std::int32_t nb = m >= 0 ? m : c.corner[corner ^ (1 << k)];
      const std::uint32_t d = m >= 0 ? s / 2 : s;
      if (d < dist[slot]) {
        dist[slot] = d;
        best[slot] = nb;
      }
    }
  }
  int count = 0;
  for (int i = 0; i < 6; ++i) {
    if (best[i] >= 0) out[count++] = best[i];
  }
  return count;
}

std::size_t OctreeData::bytes() const {
  std::size_t b = sizeof(*this);
  b += cells.capacity() * sizeof(Cell) + subdiv.capacity() * sizeof(Subdivision);
  b += child.capacity() * sizeof(std::int32_t);
  b += t.capacity() * sizeof(Eigen::Matrix3d) + key.capacity() * sizeof(std::uint64_t);
  b += (hmin.capacity() + hmax.capacity()) * sizeof(double);
  b += scratch.nbs.capacity() * sizeof(scratch.nbs[0]) + scratch.count.capacity() +
       scratch.flags.capacity() + scratch.used.capacity() * sizeof(std::int32_t);
  b += index.bytes();
  return b;
}

}  // namespace acsmesh::acs
