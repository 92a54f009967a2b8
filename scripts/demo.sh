#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, starts acsmesh-server on
# loopback, remeshes the bundled sample (fandisk) through it with the CLI, writes the result to
# out/ (OBJ, quality report, a picture) and stops the server.
# Usage: scripts/demo.sh [MESH]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/setup.sh
bash scripts/build.sh "$root/build" -DACSMESH_BUILD_SERVER=ON >/dev/null
bin="$root/build/bin"
sample=${1:-"$root/tests/data/fandisk.off"}
mkdir -p "$root/out"
port_file=$(mktemp)
"$bin/acsmesh-server" --listen 127.0.0.1:0 --port-file "$port_file" --drain-delay 0 \
  2>"$root/out/server.log" &
server=$!
trap 'kill -TERM $server 2>/dev/null; wait $server 2>/dev/null; rm -f "$port_file"' EXIT
for _ in $(seq 100); do [ -s "$port_file" ] && break; sleep 0.1; done
[ -s "$port_file" ] || { echo "acsmesh-server did not start; see out/server.log" >&2; exit 1; }
addr=127.0.0.1:$(cat "$port_file")
echo "== acsmesh-server listening on $addr =="
echo "== acsmesh remesh $sample --server $addr =="
"$bin/acsmesh" remesh "$sample" -o "$root/out/sample_remeshed.obj" --server "$addr" \
  --report "$root/out/sample_report.json"
"$bin/acsmesh" render "$root/out/sample_remeshed.obj" -o "$root/out/sample_remeshed.png" \
  --azimuth 200
echo "result: out/sample_remeshed.obj, report: out/sample_report.json, picture: out/sample_remeshed.png"
