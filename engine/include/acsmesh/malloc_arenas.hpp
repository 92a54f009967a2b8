#pragma once
// glibc gives each thread that allocates while the others hold the main arena an arena of its
// own, and freed memory in those arenas mostly stays resident. In one remesh job the TBB workers'
// share of the parallel stages' buffers then stays behind: bunny_loop2's peak was 449 or 499 MB
// from run to run (whether a worker got its own arena), and 442 MB in every run with one arena,
// at the same time (docs/benchmarks.md).

namespace acsmesh {

// For a process that runs one job at a time (the CLI, the benches): all threads allocate from
// the main arena. Call first thing in main(), before any thread starts. Does nothing where the
// user already chose (MALLOC_ARENA_MAX, or arena_max in GLIBC_TUNABLES) and off glibc. Returns
// whether it set the limit.
bool use_one_malloc_arena();

}  // namespace acsmesh
