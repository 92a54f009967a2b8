#pragma once
// glibc gives each thread that allocates while the others hold the main arena an arena of its
// own, and freed memory in those arenas mostly stays resident. In one remesh job the TBB workers'
// share of the parallel stages' buffers then stays behind: bunny_loop2's peak was 449 or 499 MB
// from run to run (whether a worker got its own arena), and 442 MB in every run with one arena,
// at the same time (docs/benchmarks.md).

namespace acsmesh {

// All threads allocate from the main arena: the CLI and the benches (one job a process), and
// the server, where the main arena is also the only one whose heap glibc 2.36's
// glibc.malloc.hugetlb=1 advises for huge pages (the other arenas' heaps stay in 4 KiB pages;
// decision 0009). Call first thing in main(), before any thread starts. Does nothing where the
// user already chose (MALLOC_ARENA_MAX, or arena_max in GLIBC_TUNABLES) and off glibc. Returns
// whether it set the limit.
bool use_one_malloc_arena();

}  // namespace acsmesh
