#!/usr/bin/env bash
# Failover through a real nginx (Debian, configured from docker/nginx/acsmesh.conf.template) in
# front of three real acsmesh-server replicas sharing one --state-dir: a session made through
# nginx (upload, control space, a source, remesh) whose replica is killed with -9 is resumed on
# another replica from the shared directory by the same clients calling nginx again, with the
# same control space (QueryMetric, ExportControlSpace equal), input and result (downloaded
# bytes equal) and the same result on a new Remesh. It also records which call fails right
# after the kill and why (docs/deployment.md "Failover"): nginx answers the first call routed
# to the dead replica itself (502 = UNAVAILABLE), marks it down and rehashes the next calls to a
# live replica, which loads the session: a NOT_FOUND never appears on this path.
# Usage: service_nginx_failover_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
source "$(dirname "$0")/nginx_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
skip_without_nginx
drive() { "$py" "$root/tests/integration/checkpoint_client.py" "$proxy" - "$@"; }
same() { "$py" -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1])) == json.load(open(sys.argv[2])) else 1)" "$1" "$2"; }
field() { json "$1" "j.get('$2')"; }
kill_backend() {  # kill_backend I: SIGKILL replica I and reap it
  kill -KILL "${backend_pid[$1]}" 2>/dev/null
  wait "${backend_pid[$1]}" 2>/dev/null
}
cli() { "$bin" "$@" --server "$proxy"; }
state=$tmp/state
backend_flags=(--state-dir "$state")
for i in 1 2 3; do start_backend "$i"; done
start_nginx 1 2 3 || exit 1

# -- a session through nginx -----------------------------------------------------------------
s=$(drive setup "$data/fandisk.off")
check "session set up through nginx" grep -qxE '[0-9a-f]{32}' <<<"$s"
printf '0 0 0\n0.1 -0.2 0.05\n-0.3 0.25 0.1\n0.4 0.4 -0.4\n' >"$tmp/points.txt"
cli query "$s" "$tmp/points.txt" -o "$tmp/q_before.txt" >/dev/null
cli download "$s" --result -o "$tmp/result_before.drc" >/dev/null
cli download "$s" -o "$tmp/input_before.drc" >/dev/null
drive snapshot "$s" >"$tmp/before.json"
check "CLI query and downloads before the kill" test -s "$tmp/q_before.txt" -a -s "$tmp/result_before.drc"
held=$(backend_of "$s")
check "every call on one replica ($held)" grep -qxE '[1-3]' <<<"$held"

# -- kill -9 its replica; the first call after it --------------------------------------------
bad_gateway() { grep -c '" 502 ' "$tmp/nginx/access.log"; }
kill_backend "$held"
ACSMESH_RETRY_NOT_FOUND=0 ACSMESH_MAX_ATTEMPTS=1 drive get "$s" >"$tmp/first.txt" 2>"$tmp/first.err"
echo "first call after the kill, client retries off: $(tail -1 "$tmp/first.err")"
# nginx got connection refused from the dead replica and (grpc_next_upstream off) answered 502
# itself, which gRPC maps to UNAVAILABLE; it marks the replica down (max_fails=1) for
# fail_timeout=10s and hashes the next calls to the next replica on the ring.
check "first call after the kill, retries off: UNAVAILABLE (nginx's 502)" grep -qx UNAVAILABLE "$tmp/first.txt"
check "nginx logged the 502" test "$(bad_gateway)" -eq 1
ACSMESH_RETRY_NOT_FOUND=0 ACSMESH_MAX_ATTEMPTS=1 drive get "$s" >"$tmp/second.txt" 2>&1
check "the next call, retries still off, is OK: the live replica loads the session (no NOT_FOUND)" \
  grep -qx "$s" "$tmp/second.txt"

# -- the same clients again: resumed from the shared state directory -------------------------
drive snapshot "$s" >"$tmp/after.json"
check "resumed: same versions, parameters, metric, control space and result digest" \
  same "$tmp/before.json" "$tmp/after.json"
now=$(backend_of "$s")
check "the session now also has calls on a live replica ($now)" test "$(wc -w <<<"$now")" -eq 2
new=${now/$held/}
new=${new// /}
check "the live replica loaded it from the directory" grep -q "loaded session $s" "$tmp/backend-$new.log"
cli query "$s" "$tmp/points.txt" -o "$tmp/q_after.txt" >/dev/null
check "CLI QueryMetric results equal to before" cmp -s "$tmp/q_before.txt" "$tmp/q_after.txt"
cli download "$s" --result -o "$tmp/result_after.drc" >/dev/null
check "CLI download of the result: same bytes" cmp -s "$tmp/result_before.drc" "$tmp/result_after.drc"
cli download "$s" -o "$tmp/input_after.drc" >/dev/null
check "CLI download of the input: same bytes" cmp -s "$tmp/input_before.drc" "$tmp/input_after.drc"
# Remesh and AddMetricSources are not retried by the client on UNAVAILABLE (docs/deployment.md):
# their caller decides. On a loaded machine the calls since the kill can outlast fail_timeout,
# and nginx then tries the dead replica again for one call, which may be one of these two. Like
# such a caller, try once more, and only when that UNAVAILABLE was a new nginx 502.
again_after_502() {
  local before out
  before=$(bad_gateway)
  out=$(drive "$@") && { printf '%s\n' "$out"; return 0; }
  if [ "$out" != UNAVAILABLE ] || [ "$(bad_gateway)" -le "$before" ]; then
    printf '%s\n' "$out"
    return 1
  fi
  echo "drive $1: nginx's 502 after fail_timeout ran out, tried once more" >&2
  drive "$@"
}
again_after_502 remesh "$s" >"$tmp/remesh.json"
check "a new Remesh gives the same result" \
  test "$(field "$tmp/remesh.json" result_sha)" = "$(field "$tmp/before.json" download_sha)"
v=$(again_after_502 add "$s")
check "the session takes changes on its new replica (control space version 3)" test "$v" = 3

# -- the dead replica's down mark runs out after fail_timeout (10 s): nginx tries it again for
# one call, which gets 502 again; the Python client's UNAVAILABLE retry hides it.
sleep 11
before_502=$(bad_gateway)
drive snapshot "$s" >"$tmp/after_timeout.json"
check "after fail_timeout: the Python client's first call hit the dead replica (a 502)" \
  test "$(bad_gateway)" -eq $((before_502 + 1))
check "... and its retry went on: the snapshot has the change (control space version 3)" \
  test "$(field "$tmp/after_timeout.json" control_space_version)" = 3

# -- second failover, right after a change: the change is not lost ---------------------------
drive snapshot "$s" >"$tmp/before2.json"
kill_backend "$new"
before_502=$(bad_gateway)
cli session get "$s" >"$tmp/get2.json" 2>"$tmp/get2.err"
check "C++ CLI right after the second kill: exit 0" test $? -eq 0
check "... its first try got nginx's 502" test "$(bad_gateway)" -eq $((before_502 + 1))
check "... and its UNAVAILABLE retry found the session on the last replica" \
  grep -q '"control_space_version": *"\?3' "$tmp/get2.json"
drive snapshot "$s" >"$tmp/after2.json"
check "second failover: the change made on the second replica is there" \
  same "$tmp/before2.json" "$tmp/after2.json"
last=$(backend_of "$s")
check "the session ran on all three replicas in turn" test "$(wc -w <<<"$last")" -eq 3
cli session close "$s" >/dev/null
check "closed through nginx: its directory is gone" test ! -e "$state/$s"
finish
