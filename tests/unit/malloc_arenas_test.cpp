// use_one_malloc_arena: a thread started after it allocates from glibc's main arena, where
// without it the thread's first allocation would open an arena of its own.

#include "acsmesh/malloc_arenas.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <thread>

namespace acsmesh {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizedMalloc = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitizedMalloc = true;
#else
constexpr bool kSanitizedMalloc = false;
#endif
#else
constexpr bool kSanitizedMalloc = false;
#endif

TEST(MallocArenas, AThreadStartedAfterwardsAllocatesFromTheMainArena) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "glibc only";
#else
  if (kSanitizedMalloc) GTEST_SKIP() << "the sanitizer's allocator replaces glibc's";
  if (std::getenv("MALLOC_ARENA_MAX") != nullptr ||
      (std::getenv("GLIBC_TUNABLES") != nullptr &&
       std::strstr(std::getenv("GLIBC_TUNABLES"), "arena_max") != nullptr)) {
    GTEST_SKIP() << "the environment already sets the arena limit";
  }
  // Arenas other threads opened earlier in this process would be reused; ctest runs each test
  // in a process of its own, where this one is the only thread.
  const auto threads = std::distance(std::filesystem::directory_iterator("/proc/self/task"),
                                     std::filesystem::directory_iterator());
  if (threads != 1) GTEST_SKIP() << "other threads are running (run the test on its own)";
  ASSERT_TRUE(use_one_malloc_arena());
  bool main_arena = false;
  std::thread([&] {
    void* p = std::malloc(200);
    // glibc marks a chunk from any arena but the main one in its size word (NON_MAIN_ARENA).
    // malloc wrote that word; GCC, which sees only the 200 bytes after it, would call the
    // read out of bounds and uninitialised.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
    main_arena = (static_cast<const std::size_t*>(p)[-1] & 0x4) == 0;
#pragma GCC diagnostic pop
    std::free(p);
  }).join();
  EXPECT_TRUE(main_arena);
#endif
}

}  // namespace
}  // namespace acsmesh
