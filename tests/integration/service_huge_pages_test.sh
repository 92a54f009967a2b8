#!/usr/bin/env bash
# The real acsmesh-server and acsmesh restart themselves once with glibc's malloc asking for
# transparent huge pages (acsmesh/transparent_huge_pages.hpp) where the kernel gives them only
# on request, keep their process id and arguments, and leave a user's own choice alone.
# Usage: service_huge_pages_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
mode=$(cat /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null)
if [[ "$mode" != *"[madvise]"* ]]; then
  echo "SKIP: the kernel's THP mode is not madvise (${mode:-no THP}), so nothing restarts"
  exit 0
fi
unset GLIBC_TUNABLES ACSMESH_HUGE_PAGES
# huge_pages_logged LOG: what the server's start-up line says of malloc's huge pages.
huge_pages_logged() { sed -n 's/.* listening .*malloc huge pages \([a-z]*\)[,)].*/\1/p' "$1"; }
# advised PID: how many of the process's mappings malloc advised for huge pages (VmFlags hg).
advised() { grep -c '^VmFlags:.* hg' "/proc/$1/smaps"; }

# Unset: the server restarts, under the same process id (start_server waits on that id), with
# its flags (it wrote the port file they name), and serves.
server_log=$tmp/default.log start_server
check "restarted with huge pages" test "$(huge_pages_logged "$tmp/default.log")" = on
check "its heap is advised for huge pages" test "$(advised "$server_pid")" -gt 0
check "the restarted server serves" "$bin" health --server "$addr"

# Other tunables do not stop it.
server_log=$tmp/other.log GLIBC_TUNABLES=glibc.malloc.arena_max=4 start_server
check "beside other tunables" test "$(huge_pages_logged "$tmp/other.log")" = on
check "beside other tunables, advised" test "$(advised "$server_pid")" -gt 0

# A user's own hugetlb setting, and the opt-out, are left alone.
server_log=$tmp/own.log GLIBC_TUNABLES=glibc.malloc.hugetlb=0 start_server
check "hugetlb=0 respected" test "$(huge_pages_logged "$tmp/own.log")" = off
check "hugetlb=0, nothing advised" test "$(advised "$server_pid")" -eq 0
server_log=$tmp/optout.log ACSMESH_HUGE_PAGES=0 start_server
check "ACSMESH_HUGE_PAGES=0 opts out" test "$(huge_pages_logged "$tmp/optout.log")" = off
check "opted out, nothing advised" test "$(advised "$server_pid")" -eq 0

# The CLI restarts the same way with its arguments intact: a remesh gives the same bytes as
# one that does not restart.
"$bin" remesh "$data/fandisk.off" -o "$tmp/restarted.ply" >/dev/null
check "restarted CLI exit 0" test $? -eq 0
ACSMESH_HUGE_PAGES=0 "$bin" remesh "$data/fandisk.off" -o "$tmp/plain.ply" >/dev/null
check "opted-out CLI exit 0" test $? -eq 0
check "same output either way" cmp -s "$tmp/restarted.ply" "$tmp/plain.ply"
finish
