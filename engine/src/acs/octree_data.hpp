#pragma once
// Internal data of OctreeControlSpace. Lattice: the finest level (depth 15 below a root cell)
// has integer coordinates per axis in [0, roots·2^15] (21 bits), so a node key packs x, y, z
// into 63 bits. Cells (inner and leaves) live in one vector; the first roots.prod() entries
// are the root cells in x-fastest order.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "acsmesh/control_space.hpp"
#include "node_key_index.hpp"

namespace acsmesh::acs {

constexpr int kMaxLevels = 15;
constexpr int kLatticeBits = 21;
constexpr int kMaxRootsPerAxis = 32;

using Lattice = std::array<std::uint32_t, 3>;

inline std::uint64_t pack_key(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return std::uint64_t{x} | (std::uint64_t{y} << kLatticeBits) |
         (std::uint64_t{z} << (2 * kLatticeBits));
}
inline Lattice unpack_key(std::uint64_t k) {
  constexpr std::uint64_t m = (std::uint64_t{1} << kLatticeBits) - 1;
  return {static_cast<std::uint32_t>(k & m), static_cast<std::uint32_t>((k >> kLatticeBits) & m),
          static_cast<std::uint32_t>((k >> (2 * kLatticeBits)) & m)};
}

struct Cell {
  Lattice origin{};                      // lattice coordinates of the min corner
  std::int32_t first_child = -1;         // -1 for a leaf; children are 8 consecutive cells
  std::int32_t sub = -1;                 // leaf with real nodes at child positions: index in subdiv
  std::uint8_t level = 0;                // 0 = root cell
  std::array<std::int32_t, 8> corner{};  // node index; bit 0 = +x, bit 1 = +y, bit 2 = +z
};

// The 27 points of a leaf's virtual subdivision, index a + 3b + 9c (a, b, c in 0..2); -1 where
// the point is no real node (its value is then derived from the leaf's corners).
using Subdivision = std::array<std::int32_t, 27>;

// Per-node state of a gradation smoothing run. It lives with the data between runs, clean
// (count -1, flags 0), and a run resets only the entries it used (listed in used), so that
// smoothing after an update costs O(nodes it reaches) rather than O(all nodes).
struct SmoothScratch {
  std::vector<std::array<std::int32_t, 6>> nbs;  // edge neighbours, valid when count >= 0
  std::vector<std::int8_t> count;                // -1: not computed in this run
  std::vector<std::uint8_t> flags;               // kHanging | kPopped | kChanged
  std::vector<std::int32_t> used;                // nodes whose count is set
  static constexpr std::uint8_t kHanging = 1, kPopped = 2, kChanged = 4;
};

struct OctreeData {
  ControlSpaceParameters params;
  Eigen::AlignedBox3d box;
  std::array<int, 3> roots{1, 1, 1};
  Lattice extent{};      // roots[i] << kMaxLevels
  Eigen::Vector3d unit;  // physical length of one lattice step per axis
  std::vector<Cell> cells;
  // cells[c].first_child again, packed: point location reads only this (4 bytes per cell
  // instead of a 56-byte Cell per level), so descents stay in cache. Kept by push_cell and
  // set_children, the only writers of first_child.
  std::vector<std::int32_t> child;
  // Most cells split() may reach (0 = no cap); past it split() throws InputError(kTooLarge).
  std::size_t max_cells = 0;
  std::vector<Subdivision> subdiv;
  std::vector<Eigen::Matrix3d> t;  // node length forms
  std::vector<std::uint64_t> key;  // node lattice keys
  std::vector<double> hmin, hmax;  // cached extreme sizes of each node (gradation filter)
  NodeKeyIndex index;              // key -> node
  SmoothScratch scratch;  // gradation smoothing's per-node state (clean between runs)

  // Sets up the root grid over box (already inflated) filled with isotropic params.h_max; the
  // grid follows the box aspect unless given (the loader restores the stored one).
  void init(const Eigen::AlignedBox3d& inflated_box, const ControlSpaceParameters& p,
            const std::array<int, 3>* grid = nullptr);
  // Removes all refinement and resets every node to the maximum metric.
  void reset() { init(box, params); }

  static std::uint32_t cell_size(int level) { return std::uint32_t{1} << (kMaxLevels - level); }
  bool is_leaf(std::int32_t c) const { return cells[c].first_child < 0; }
  void push_cell(const Cell& c) {
    cells.push_back(c);
    child.push_back(c.first_child);
  }
  void set_children(std::int32_t c, std::int32_t first) {
    cells[c].first_child = first;
    child[c] = first;
  }

  // Root cell containing the lattice unit cube with min corner (x, y, z) (each < extent).
  std::int32_t root_of(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    return static_cast<std::int32_t>(
        ((z >> kMaxLevels) * static_cast<std::uint32_t>(roots[1]) + (y >> kMaxLevels)) *
            static_cast<std::uint32_t>(roots[0]) +
        (x >> kMaxLevels));
  }
  // Descends from cell c at level to the leaf containing the unit cube (x, y, z); path[l]
  // receives the cell at each level l passed (path may be null). Returns the leaf, and its
  // level in level.
  std::int32_t descend(std::int32_t c, int& level, std::uint32_t x, std::uint32_t y,
                       std::uint32_t z, std::int32_t* path) const {
    for (std::int32_t f = child[c]; f >= 0; f = child[c]) {
      const int shift = kMaxLevels - 1 - level;
      c = f + static_cast<std::int32_t>(((x >> shift) & 1u) | (((y >> shift) & 1u) << 1) |
                                        (((z >> shift) & 1u) << 2));
      ++level;
      if (path) path[level] = c;
    }
    return c;
  }

  // Leaf containing the lattice unit cube with min corner (x, y, z) (each < extent).
  std::int32_t locate(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;
  // Lattice coordinates (continuous, clamped into the box) of a physical point.
  Eigen::Vector3d to_lattice(const Eigen::Vector3d& p) const;
  // Leaf containing a continuous lattice point g (clamped to the extent).
  std::int32_t locate(const Eigen::Vector3d& g) const;
  Eigen::Vector3d position(std::uint64_t k) const;
  Eigen::Vector3d position(std::int32_t node) const { return position(key[node]); }

  // Node index at lattice point, -1 if none.
  std::int32_t node_at(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;
  std::int32_t add_node(std::uint64_t k, const Eigen::Matrix3d& value);
  void set_node(std::int32_t n, const Eigen::Matrix3d& value);
  // set_node with the value's extreme sizes already known (smoothing computes them).
  void set_node(std::int32_t n, const Eigen::Matrix3d& value, double h_lo, double h_hi) {
    t[n] = value;
    hmin[n] = h_lo;
    hmax[n] = h_hi;
  }

  // Length form at continuous lattice point g in leaf (linear on T, continuous across levels).
  Eigen::Matrix3d value_in_leaf(std::int32_t leaf, const Eigen::Vector3d& g) const;
  // The 8 node values and trilinear weights used at g in leaf (for log-Euclidean queries).
  void stencil_in_leaf(std::int32_t leaf, const Eigen::Vector3d& g,
                       std::array<Eigen::Matrix3d, 8>& values,
                       std::array<double, 8>& weights) const;

  // Splits a leaf (after splitting coarser touching leaves first, recursively, for 2:1
  // balance). New nodes take the field's value, so a split never changes the field. on_split
  // is called for every cell split, after its children exist; new nodes are appended to
  // created when given. Returns the number of cells split.
  std::size_t split(std::int32_t leaf, std::vector<std::int32_t>* created,
                    const std::function<void(std::int32_t)>* on_split);
  // Splits a leaf without balancing or refreshing tables; new nodes get value (the loader).
  void split_raw(std::int32_t leaf, const Eigen::Matrix3d& value);
  // True when no leaf touches a leaf more than one level finer.
  bool balanced() const;
  // Recomputes the subdivision table of a leaf from the node map.
  void refresh_subdivision(std::int32_t leaf);
  // What refresh_subdivision gives for the same-level leaf nb touching a leaf just split (nb
  // in direction d from it, with the split leaf's 27 grid points), without looking anything
  // up: only the points they share can have become real, the rest of nb's table stays.
  void share_split_points(std::int32_t nb, int dx, int dy, int dz,
                          const std::array<std::int32_t, 27>& split_points);

  // Up to 6 nodes joined to node n by a leaf edge (nearest along ±x, ±y, ±z), into out;
  // returns the count. hanging (when given) is set to whether some leaf touching n is
  // interpolated through its virtual subdivision, i.e. n is one of that leaf's 27 real points
  // (with 2:1 balance every node a leaf touches lies on its 3×3×3 grid).
  int neighbours(std::int32_t n, std::array<std::int32_t, 6>& out, bool* hanging = nullptr) const;

  // Leaf touching cell c in direction d (each in -1..1), or -1 outside the lattice.
  std::int32_t neighbour_leaf(std::int32_t c, int dx, int dy, int dz) const;

  std::size_t bytes() const;

 private:
  // Stores a leaf's subdivision table, or drops it when no point at a child position is real.
  void store_subdivision(std::int32_t leaf, const Subdivision& sd, bool any);
};

}  // namespace acsmesh::acs
