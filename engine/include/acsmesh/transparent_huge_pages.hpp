#pragma once
// Where the kernel gives transparent huge pages only to memory that asks for them (THP mode
// "madvise", the default of many distributions), glibc's malloc asks only when told so at start
// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1). Without it every fresh 4 KiB page of the large mesh
// arrays costs a page fault: 226 000 of them on bunny_loop2, 1.3 s of its 11.3 s on this
// machine's virtual CPUs (docs/decisions/0005-transparent-huge-pages.md).

#include <optional>
#include <string>
#include <string_view>

namespace acsmesh {

// The GLIBC_TUNABLES value to restart with, or nothing when restarting would change nothing or
// the user chose: `tunables` (the current GLIBC_TUNABLES, may be null) already sets hugetlb;
// `opt_out` (ACSMESH_HUGE_PAGES, may be null) is "0"; `thp_mode` (the contents of
// /sys/kernel/mm/transparent_hugepage/enabled) does not select "madvise".
std::optional<std::string> tunables_for_huge_pages(const char* tunables, const char* opt_out,
                                                   std::string_view thp_mode);

// For the executables: when tunables_for_huge_pages asks for it, sets GLIBC_TUNABLES and
// executes /proc/self/exe again with the same arguments (same process id). Returns only when it
// did not (no glibc, nothing to change, or the exec failed, when GLIBC_TUNABLES is restored).
// Call first thing in main(), before any thread starts or output is written.
void restart_with_transparent_huge_pages(char** argv);

// Whether this process's malloc asks for huge pages (glibc.malloc.hugetlb=1 in GLIBC_TUNABLES,
// as glibc read it at start), for the server's start-up log line.
bool malloc_asks_for_huge_pages();

}  // namespace acsmesh
