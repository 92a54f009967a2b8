#!/usr/bin/env bash
# Transient server memory of messages gRPC refuses (a 10^7-point QueryMetric, one 40 MiB upload
# message) and the upload throughput that the HTTP/2 flow-control settings could cost, each case
# on a fresh server with the hostile suite's limits (docs/reliability.md, "gRPC buffering").
# Usage: bench/service/grpc_buffer_probe.sh BUILD_DIR [MESH] [REPEATS]   extra server flags: $SERVER_FLAGS,
# cases: $PROBE_CASES (default: query chunk transfer upload)
set -euo pipefail
build=$1
mesh=${2:-/work/shared/data/meshes/bunny_loop2.ply}
repeats=${3:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
py=/usr/bin/python3
export PYTHONPATH="$build/python:$root/client/python"
tmp=$(mktemp -d)
server=
trap '[ -n "$server" ] && kill -TERM $server 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"' EXIT

# run_case "SERVER FLAGS" CASE ARG: a fresh server, one probe, the server stopped.
run_case() {
  rm -f "$tmp/port"
  # shellcheck disable=SC2086
  "$build/bin/acsmesh-server" --listen 127.0.0.1:0 --port-file "$tmp/port" --drain-delay 0 \
    --grace-period 1 --engine-threads 1 $1 ${SERVER_FLAGS:-} 2>>"$tmp/server.log" &
  server=$!
  for _ in $(seq 100); do [ -s "$tmp/port" ] && break; sleep 0.1; done
  "$py" "$root/bench/service/grpc_buffer_probe.py" "127.0.0.1:$(cat "$tmp/port")" "$server" "$2" "$3"
  kill -TERM "$server"
  wait "$server" || true
  server=
}

hostile="--memory-budget $((64 << 20)) --max-upload-bytes $((128 << 20)) --max-query-points 20000
  --max-sources-per-call 1000 --max-mesh-faces 200000"
big="--memory-budget $((1 << 30)) --max-upload-bytes $((512 << 20))"
cases=${PROBE_CASES:-query chunk transfer upload}
for c in $cases; do
  case $c in
    query) run_case "$hostile" query 10000000 ;;
    chunk) run_case "$hostile" chunk 40 ;;
    transfer) for _ in $(seq "$repeats"); do run_case "$big" transfer 256; done ;;
    upload) for _ in $(seq "$repeats"); do run_case "$big" upload "$mesh"; done ;;
  esac
done
