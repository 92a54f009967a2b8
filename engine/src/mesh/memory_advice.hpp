#pragma once
// Transparent huge pages for large, freshly reserved buffers. On this kind of VM a 4 KiB page
// fault costs microseconds and dominated reading and preparing million-face meshes; asking the
// kernel for 2 MiB pages where a buffer spans them cuts the faults 512-fold. Only advice: a
// kernel without THP (or with it disabled) ignores it and nothing changes.

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace acsmesh {

// Advises huge pages for the 2 MiB-aligned part of [data, data + bytes).
inline void advise_huge_pages(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHuge - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

// Reserves capacity for n elements and advises huge pages for the new, untouched buffer.
template <typename T, typename A>
void reserve_large(std::vector<T, A>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace acsmesh
