#pragma once
// Hands the whole free pages of the heap back to the system. A stage that frees large arrays
// leaves them in the heap as free chunks that stay resident, and glibc reuses a chunk only for
// an allocation that fits in it: on bunny_loop2 OpenMesh's compaction (before compact_stably)
// allocated its 18 MB of handle maps beside 20 MB of such chunks, at the remesh's memory peak.

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace acsmesh {

inline void release_free_heap_pages() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace acsmesh
