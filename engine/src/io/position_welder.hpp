#pragma once
// PositionWelder: maps each distinct position to one vertex id, for formats that store every
// triangle with its own copies of the corners (STL). Positions are equal when their doubles are
// bit-identical, except that -0.0 and +0.0 count as the same coordinate: exporters write both
// for the same point, and keeping them apart would leave cracks. An open-addressing table of
// vertex ids keeps it compact (4 bytes a slot) and fast; callers must pass finite positions.

#include <bit>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace acsmesh::io {

class PositionWelder {
 public:
  // Appends new positions to `points`; expected_vertices sizes the first table.
  PositionWelder(std::vector<Eigen::Vector3d>& points, std::size_t expected_vertices)
      : points_(points) {
    std::size_t cap = 16;
    while (cap < 2 * expected_vertices) cap *= 2;
    slots_.assign(cap, 0);
  }

  // The id of the vertex at p, adding it when it is new.
  std::uint32_t id(Eigen::Vector3d p) {
    p = p + Eigen::Vector3d::Zero();  // -0.0 + 0.0 == +0.0: one bit pattern for zero
    std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash(p) & mask;; i = (i + 1) & mask) {
      std::uint32_t s = slots_[i];
      if (s == 0) {
        auto new_id = static_cast<std::uint32_t>(points_.size());
        points_.push_back(p);
        slots_[i] = new_id + 1;
        if (2 * points_.size() > slots_.size()) grow();
        return new_id;
      }
      if (points_[s - 1] == p) return s - 1;
    }
  }

 private:
  static std::uint64_t mix(std::uint64_t h) {
    // splitmix64 finaliser: spreads nearby coordinates over the whole table.
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebULL;
    return h ^ (h >> 31);
  }
  static std::size_t hash(const Eigen::Vector3d& p) {
    std::uint64_t h = mix(std::bit_cast<std::uint64_t>(p.x()));
    h = mix(h ^ std::bit_cast<std::uint64_t>(p.y()));
    h = mix(h ^ std::bit_cast<std::uint64_t>(p.z()));
    return static_cast<std::size_t>(h);
  }
  void grow() {
    std::vector<std::uint32_t> bigger(slots_.size() * 2, 0);
    std::size_t mask = bigger.size() - 1;
    for (std::uint32_t s : slots_) {
      if (s == 0) continue;
      std::size_t i = hash(points_[s - 1]) & mask;
      while (bigger[i] != 0) i = (i + 1) & mask;
      bigger[i] = s;
    }
    slots_.swap(bigger);
  }

  std::vector<Eigen::Vector3d>& points_;
  std::vector<std::uint32_t> slots_;
};

}  // namespace acsmesh::io
