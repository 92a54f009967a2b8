#pragma once
// Map from node lattice key to node index: open addressing with linear probing in one array
// of (key, node) slots, at most half full. Splits look up all 27 points of a cell and the
// 19 non-corner points of each of its 26 neighbours; with std::unordered_map those lookups
// (a modulo by a prime and a pointer chase per bucket) were a quarter of the INT build.
// Nothing iterates the map, so its layout cannot reach any result.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace acsmesh::acs {

class NodeKeyIndex {
 public:
  // Node stored under key k, or -1.
  std::int32_t find(std::uint64_t k) const {
    if (slots_.empty()) return -1;
    for (std::size_t i = home(k);; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.key == k) return s.node;
      if (s.key == kEmpty) return -1;
    }
  }
  // Stores node under key k, which must not be stored yet.
  void insert(std::uint64_t k, std::int32_t node) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    place(k, node);
    ++size_;
  }
  void clear() {
    slots_.clear();
    mask_ = 0;
    size_ = 0;
  }
  std::size_t size() const { return size_; }
  std::size_t bytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  // Lattice keys use 63 bits, so all ones is never a key.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  struct Slot {
    std::uint64_t key = kEmpty;
    std::int32_t node = -1;
  };

  // Keys of neighbouring nodes differ in a few bits of one coordinate field: mix all bits
  // into the slot number (the 64-bit finaliser of MurmurHash3).
  std::size_t home(std::uint64_t k) const {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    k *= 0xc4ceb9fe1a85ec53ULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k) & mask_;
  }
  void place(std::uint64_t k, std::int32_t node) {
    std::size_t i = home(k);
    while (slots_[i].key != kEmpty) i = (i + 1) & mask_;
    slots_[i] = Slot{k, node};
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : 2 * old.size(), Slot{});
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.key != kEmpty) place(s.key, s.node);
    }
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace acsmesh::acs
