#include "acsmesh/intersection_order.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

namespace acsmesh {
namespace {

// splitmix64: a fixed generator of our own, so the permutation is the same on every platform
// (the standard distributions are not).
std::uint64_t next_random(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Fisher-Yates with a fixed seed: the permutation depends on the length alone.
void scramble_window(std::span<MetricSource> window) {
  std::uint64_t state = 0x5eed5eed5eed5eedULL;
  for (std::size_t i = window.size(); i > 1; --i) {
    std::swap(window[i - 1], window[next_random(state) % i]);
  }
}

}  // namespace

void scramble_for_intersection(std::span<MetricSource> sources) {
  for (std::size_t begin = 0; begin < sources.size(); begin += kIntersectionWindow) {
    scramble_window(sources.subspan(begin, std::min(kIntersectionWindow, sources.size() - begin)));
  }
}

ScrambledSourceStream::ScrambledSourceStream(Insert insert) : insert_(std::move(insert)) {}

void ScrambledSourceStream::add(std::span<const MetricSource> piece) {
  while (!piece.empty()) {
    const std::size_t take = std::min(piece.size(), kIntersectionWindow - window_.size());
    window_.insert(window_.end(), piece.begin(), piece.begin() + static_cast<std::ptrdiff_t>(take));
    piece = piece.subspan(take);
    if (window_.size() == kIntersectionWindow) flush();
  }
}

void ScrambledSourceStream::finish() {
  if (!window_.empty()) flush();
}

void ScrambledSourceStream::flush() {
  scramble_window(window_);
  insert_(window_);
  window_.clear();
}

}  // namespace acsmesh
