#!/usr/bin/env bash
# Checkpoint and restore figures of --state-dir (docs/checkpoints.md), run once: one session
# with MESH uploaded, its control space built and one source added; the server's debug log times
# each checkpoint write (inside the call, fsync included); then kill -9 and a restart time the
# restore (read, verify, decode and prepare the mesh again, deserialize the control space).
# Usage: bench/service/checkpoint_bench.sh BUILD_DIR MESH [STATE_PARENT]
set -euo pipefail
build=$1
mesh=$2
bin="$build/bin"
py=/usr/bin/python3
tmp=$(mktemp -d "${3:-/tmp}/acsmesh-ckpt.XXXXXX")
state="$tmp/state"
server=
trap '[ -n "$server" ] && kill -KILL $server 2>/dev/null; rm -rf "$tmp"' EXIT
start() {
  rm -f "$tmp/port"
  "$bin/acsmesh-server" --listen 127.0.0.1:0 --port-file "$tmp/port" --drain-delay 0 \
    --state-dir "$state" --log-level debug 2>>"$tmp/server.log" &
  server=$!
  for _ in $(seq 600); do [ -s "$tmp/port" ] && break; sleep 0.1; done
  addr=127.0.0.1:$(cat "$tmp/port")
}
now() { date +%s.%N; }
secs() { "$py" -c "print(f'{$2 - $1:.3f}')"; }

start
s=$("$bin/acsmesh" session create --server "$addr" --id-only)
t0=$(now); "$bin/acsmesh" upload "$s" "$mesh" --server "$addr" >/dev/null; t1=$(now)
echo "upload of $(basename "$mesh") ($(stat -c %s "$mesh") bytes): $(secs "$t0" "$t1") s call"
t0=$(now); "$bin/acsmesh" build-acs "$s" --server "$addr" >/dev/null; t1=$(now)
echo "build-acs: $(secs "$t0" "$t1") s call"
# One isotropic source at the box centre, 1/200 of the diagonal.
"$bin/acsmesh" info --json "$mesh" | "$py" -c "
import json, sys
j = json.load(sys.stdin); lo, hi = j['bbox']['min'], j['bbox']['max']
h = j['diagonal'] / 200
print(*[(a + b) / 2 for a, b in zip(lo, hi)], h, 0, 0, h, 0, h)" >"$tmp/src.txt"
t0=$(now); "$bin/acsmesh" sources add "$s" "$tmp/src.txt" --server "$addr" >/dev/null; t1=$(now)
echo "sources add: $(secs "$t0" "$t1") s call"
echo "-- checkpoint writes (server log):"
grep -o "checkpoint session.*" "$tmp/server.log"
echo "-- on disk:"
ls -l "$state/$s" | tail -n +2 | awk '{print $5, $9}'
kill -KILL "$server"; wait "$server" 2>/dev/null || true
t0=$(now); start; t1=$(now)
echo "-- restart with the session: $(secs "$t0" "$t1") s to listening"
grep -o "restored session.*\|restore .*" "$tmp/server.log"
"$bin/acsmesh" session get "$s" --server "$addr" >/dev/null && echo "session back"
