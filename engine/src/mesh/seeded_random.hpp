#pragma once
// SeededRandom: uniform doubles from the fully specified mt19937_64 bit stream. The standard's
// distributions differ between library implementations; this does not, so generated test models
// are the same on every machine.

#include <cstddef>
#include <cstdint>
#include <random>

namespace acsmesh {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * n); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace acsmesh
