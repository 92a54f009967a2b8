#!/usr/bin/env bash
# Faults of a real acsmesh-server with --state-dir (docs/checkpoints.md "State-directory
# faults"): (a) kill -9 at a random moment during a load of AddMetricSources/SetParameters on
# several sessions: after the restart every session is at its last acknowledged change or at
# the one in flight, never older; (b) the state directory's filesystem full (a 4 MiB tmpfs;
# needs root and mount, else SKIP): calls that must write fail with INTERNAL naming the state
# directory, calls that only read still work, and after freeing space a restart loads every
# session in its last durable state.
# Usage: service_state_faults_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
faults() { "$py" "$root/tests/integration/state_faults_client.py" "$addr" "$@"; }
drive() { "$py" "$root/tests/integration/checkpoint_client.py" "$addr" - "$@"; }
same() { "$py" -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1])) == json.load(open(sys.argv[2])) else 1)" "$1" "$2"; }
kill9() {
  kill -KILL "$server_pid" 2>/dev/null
  wait "$server_pid" 2>/dev/null
}

# -- (a) kill -9 during load ----------------------------------------------------------------
state=$tmp/state
start_server --state-dir "$state"
faults setup "$tmp/load.json" "$data/cylinder.obj"
check "6 sessions set up" test "$(json "$tmp/load.json" "len(j['sessions'])")" = 6
for round in 1 2; do
  base=$(cat "$tmp/load.json.log" 2>/dev/null | grep -c '^ack')
  faults load "$tmp/load.json" >"$tmp/load.out" 2>&1 &
  loader=$!
  # A random moment once the load runs (at least 10 acknowledged changes in this round).
  for _ in $(seq 400); do
    [ "$(cat "$tmp/load.json.log" 2>/dev/null | grep -c '^ack')" -ge $((base + 16)) ] && break
    sleep 0.05
  done
  sleep "0.$((RANDOM % 10))$((RANDOM % 10))"
  kill9
  wait "$loader"
  cat "$tmp/load.out"
  check "round $round: the load ran until the kill" grep -q "load stopped" "$tmp/load.out"
  start_server --state-dir "$state"
  check "round $round: restart restores all 6 sessions" grep -q "6 sessions restored, 0 expired removed, 0 skipped" "$tmp/server.log"
  faults check "$tmp/load.json" >"$tmp/check.out" 2>&1
  check "round $round: every session at its last acknowledged change or the one in flight" test $? -eq 0
  cat "$tmp/check.out"
  : >"$tmp/server.log"
done
kill9

# -- (b) the state directory's filesystem full -----------------------------------------------
fs=$tmp/fs
mkdir -p "$fs"
if [ "$(id -u)" -ne 0 ] || ! mount -t tmpfs -o size=4m tmpfs "$fs" 2>"$tmp/mount.err"; then
  echo "SKIP (b) disk full: needs root and 'mount -t tmpfs' ($(cat "$tmp/mount.err" 2>/dev/null))"
  finish
  exit $?
fi
trap 'stop_servers_keep; umount "$fs" 2>/dev/null; rm -rf "$tmp"' EXIT
stop_servers_keep() { for p in "${server_pids[@]}"; do kill -TERM "$p" 2>/dev/null; wait "$p" 2>/dev/null; done; }
state=$fs/state
start_server --state-dir "$state"
s=$(drive setup "$data/cylinder.obj")
check "(b) session set up on the small filesystem" grep -qxE '[0-9a-f]{32}' <<<"$s"
drive snapshot "$s" >"$tmp/full_before.json"
(cd "$state/$s" && sha256sum -- * | sort) >"$tmp/full_sums_before.txt"
dd if=/dev/zero of="$fs/filler" bs=64k 2>/dev/null  # until ENOSPC
check "(b) the filesystem is full" test "$(df --output=avail -B1 "$fs" | tail -1)" -lt 4096
expect_write_failure() {  # CALL CMD...: the call fails with INTERNAL/RESOURCE_EXHAUSTED naming the dir
  local call=$1
  shift
  "$@" >"$tmp/w.out" 2>"$tmp/w.err"
  local rc=$?
  echo "$call on a full disk: $(tail -1 "$tmp/w.err")"
  check "(b) $call: fails" test $rc -ne 0
  check "(b) $call: INTERNAL or RESOURCE_EXHAUSTED naming the state directory" \
    grep -qE "(INTERNAL|RESOURCE_EXHAUSTED).*$state" "$tmp/w.err"
}
expect_write_failure AddMetricSources drive add "$s"
expect_write_failure CreateSession "$bin" session create --server "$addr" --id-only
expect_write_failure UploadMesh "$bin" upload "$s" "$data/suzanne.obj" --server "$addr"
"$bin" session get "$s" --server "$addr" >/dev/null
check "(b) a call that writes nothing still works" test $? -eq 0
check "(b) the session's durable files are unchanged" \
  cmp -s "$tmp/full_sums_before.txt" <(cd "$state/$s" && sha256sum -- * | sort)
rm -f "$fs/filler"
kill9
start_server --state-dir "$state"
check "(b) after freeing space the restart restores the session, nothing skipped" \
  grep -q "1 sessions restored, 0 expired removed, 0 skipped" "$tmp/server.log"
drive snapshot "$s" >"$tmp/full_after.json"
check "(b) restored in its last durable state (the failed changes are not in it)" \
  same "$tmp/full_before.json" "$tmp/full_after.json"
v=$(drive add "$s")
check "(b) with space again a change is durable" test "$v" = 3
check "(b) no temporary leftovers after that write" test -z "$(find "$state" -name '.tmp-*')"
finish
