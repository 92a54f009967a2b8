#!/usr/bin/env bash
# The real acsmesh-server allocates from glibc's one main arena (decision 0009) unless the user
# set the arena limit, says which in its start-up line, and with every session on that one
# arena concurrent remeshes still give the bytes of a lone one.
# Usage: service_malloc_arenas_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
if ! ldd "$server_bin" 2>/dev/null | grep -q 'libc\.so\.6'; then
  echo "SKIP: acsmesh-server is not linked against glibc"
  exit 0
fi
unset MALLOC_ARENA_MAX
export GLIBC_TUNABLES=glibc.malloc.hugetlb=0  # set here, so that no restart adds to it
# arenas_logged LOG: what the server's start-up line says of malloc's arenas.
arenas_logged() { sed -n 's/.* listening .*malloc arenas \([a-z]*\)).*/\1/p' "$1"; }

server_log=$tmp/default.log start_server --engine-threads 2
check "one arena by default" test "$(arenas_logged "$tmp/default.log")" = one
# Three sessions at once on the one arena, and a lone one after them: the same result bytes.
for i in 1 2 3; do
  "$bin" remesh "$data/fandisk.off" -o "$tmp/together$i.ply" --server "$addr" --quiet &
done
status=0
for job in $(jobs -p); do
  [ "$job" = "$server_pid" ] && continue
  wait "$job" || status=1
done
check "three concurrent remeshes exit 0" test "$status" -eq 0
"$bin" remesh "$data/fandisk.off" -o "$tmp/alone.ply" --server "$addr" --quiet
check "the lone remesh exits 0" test $? -eq 0
for i in 1 2 3; do
  check "concurrent result $i is the lone result" cmp -s "$tmp/together$i.ply" "$tmp/alone.ply"
done

# A limit the user set, by variable or by tunable, is left alone.
server_log=$tmp/variable.log MALLOC_ARENA_MAX=4 start_server
check "MALLOC_ARENA_MAX respected" test "$(arenas_logged "$tmp/variable.log")" = unchanged
server_log=$tmp/tunable.log GLIBC_TUNABLES=glibc.malloc.hugetlb=0:glibc.malloc.arena_max=4 \
  start_server
check "arena_max tunable respected" test "$(arenas_logged "$tmp/tunable.log")" = unchanged
"$bin" health --server "$addr" >/dev/null
check "a server with the user's limit serves" test $? -eq 0
finish
