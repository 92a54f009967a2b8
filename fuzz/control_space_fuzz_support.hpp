#pragma once
// Body of control_space_loader_fuzzer, header-only so that tests/unit/fuzz_regressions_test.cpp
// replays reproducers through exactly this code. Each input is parsed twice: as given, and with
// its payload size and FNV-1a checksum fixed up so that the fuzzer gets past the checksum into
// the structure (split flags, balance, node keys, tensors). A loaded control space must answer
// queries anywhere and serialize back to the same bytes (the format is bit-exact).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "acsmesh/control_space_io.hpp"
#include "acsmesh/input_error.hpp"
#include "acsmesh/octree_control_space.hpp"

namespace acsmesh::fuzz {

inline ControlSpaceReadLimits fuzz_control_space_limits() {
  ControlSpaceReadLimits limits;
  limits.max_bytes = std::size_t{1} << 20;
  limits.max_cells = 200'000;
  limits.max_nodes = 200'000;
  return limits;
}

// "" when bytes are rejected with InputError or load into a usable, round-tripping space.
inline const char* load_and_use_control_space(std::span<const std::uint8_t> bytes) {
  try {
    const OctreeControlSpace cs =
        deserialize_control_space(bytes, "fuzz", fuzz_control_space_limits());
    const Eigen::AlignedBox3d& box = cs.box();
    // Corners, centre and a point outside the box: queries clamp, never read out of bounds.
    for (int i = 0; i < 10; ++i) {
      Eigen::Vector3d p = box.center();
      if (i < 8) p = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
      if (i == 9) p = box.max() + box.sizes();
      (void)cs.metric_at(p);
      (void)cs.metric_at(p, InterpolationMode::kLogEuclidean);
      (void)cs.leaf_at(p);
    }
    (void)cs.stats();
    const std::vector<std::uint8_t> again = serialize_control_space(cs);
    if (again.size() != bytes.size() ||
        std::memcmp(again.data(), bytes.data(), bytes.size()) != 0) {
      return "loaded control space does not serialize back to its bytes";
    }
  } catch (const InputError&) {
  }
  return "";
}

inline const char* run_control_space_input(std::span<const std::uint8_t> raw) {
  constexpr std::size_t kHeader = 16;  // magic, version, payload size
  constexpr std::size_t kTrailer = 8;  // checksum
  if (const char* why = load_and_use_control_space(raw); *why != 0) return why;
  if (raw.size() < kHeader + kTrailer) return "";
  std::vector<std::uint8_t> fixed(raw.begin(), raw.end());
  const std::uint64_t payload = raw.size() - kHeader - kTrailer;
  std::memcpy(fixed.data() + 8, &payload, 8);
  const std::uint64_t sum =
      control_space_checksum(std::span<const std::uint8_t>(fixed.data() + kHeader, payload));
  std::memcpy(fixed.data() + raw.size() - kTrailer, &sum, 8);
  if (std::memcmp(fixed.data(), raw.data(), raw.size()) == 0) return "";
  return load_and_use_control_space(fixed);
}

}  // namespace acsmesh::fuzz
