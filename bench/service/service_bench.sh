#!/usr/bin/env bash
# End-to-end figures of the service path on loopback, in one run: remesh through the server vs
# in-process on the same mesh (overhead), upload throughput and Draco vs binary PLY bytes for
# the same mesh, and QueryMetric throughput for 1 M points through the CLI client.
# Usage: bench/service/service_bench.sh BUILD_DIR MESH [MESH...]   (BUILD_DIR with the server)
set -euo pipefail
build=$1
shift
bin="$build/bin"
py=/usr/bin/python3
tmp=$(mktemp -d)
port_file="$tmp/port"
"$bin/acsmesh-server" --listen 127.0.0.1:0 --port-file "$port_file" --drain-delay 0 \
  --max-query-points 1048576 2>"$tmp/server.log" &
server=$!
trap 'kill -TERM $server 2>/dev/null; wait $server 2>/dev/null; rm -rf "$tmp"' EXIT
for _ in $(seq 100); do [ -s "$port_file" ] && break; sleep 0.1; done
addr=127.0.0.1:$(cat "$port_file")
now() { date +%s.%N; }
secs() { "$py" -c "print(f'{$2 - $1:.3f}')"; }
# CPU seconds (user + system) of the server so far, and of one client command: on a shared
# machine CPU time is the fair figure; wall time grows with the load.
tick=$(getconf CLK_TCK)
server_cpu() { awk -v t="$tick" '{ printf "%.3f", ($14 + $15) / t }' "/proc/$server/stat"; }
cpu_of() {
  "$py" -c 'import resource, subprocess, sys
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print(f"{r.ru_utime + r.ru_stime:.3f}")' "$@"
}

for mesh in "$@"; do
  name=$(basename "$mesh")
  echo "== $name"
  t0=$(now); local_cpu=$(cpu_of "$bin/acsmesh" remesh "$mesh" -o "$tmp/local.obj" --quiet); t1=$(now)
  c0=$(server_cpu)
  client_cpu=$(cpu_of "$bin/acsmesh" remesh "$mesh" -o "$tmp/remote.obj" --server "$addr" --quiet)
  t2=$(now); c1=$(server_cpu)
  local_s=$(secs "$t0" "$t1"); remote_s=$(secs "$t1" "$t2")
  remote_cpu=$("$py" -c "print(f'{$client_cpu + $c1 - $c0:.3f}')")
  echo "remesh in-process ${local_s} s, through the service ${remote_s} s (both with the" \
    "quality report), overhead $("$py" -c "print(f'{100 * ($remote_s / $local_s - 1):.1f}')") %"
  echo "  CPU: in-process ${local_cpu} s, service ${remote_cpu} s (client ${client_cpu} s +" \
    "server $("$py" -c "print(f'{$c1 - $c0:.3f}')") s), overhead" \
    "$("$py" -c "print(f'{100 * ($remote_cpu / $local_cpu - 1):.1f}')") %"

  s=$("$bin/acsmesh" session create --server "$addr" --id-only)
  t0=$(now); "$bin/acsmesh" upload "$s" "$mesh" --server "$addr" >/dev/null; t1=$(now)
  size=$(stat -c %s "$mesh")
  up_s=$(secs "$t0" "$t1")
  echo "upload of $name ($size bytes): ${up_s} s incl. decode + preprocessing," \
    "$("$py" -c "print(f'{$size / 1e6 / $up_s:.1f}')") MB/s"
  "$bin/acsmesh" download "$s" -o "$tmp/in.drc" --server "$addr" >/dev/null
  "$bin/acsmesh" download "$s" -o "$tmp/in.ply" --format ply --server "$addr" >/dev/null
  echo "same mesh as Draco (lossless) $(stat -c %s "$tmp/in.drc") bytes vs binary PLY" \
    "$(stat -c %s "$tmp/in.ply") bytes"
  s2=$("$bin/acsmesh" session create --server "$addr" --id-only)
  t0=$(now); "$bin/acsmesh" upload "$s2" "$tmp/in.drc" --server "$addr" >/dev/null; t1=$(now)
  echo "upload of the Draco bytes: $(secs "$t0" "$t1") s"

  "$bin/acsmesh" build-acs "$s" --server "$addr" >/dev/null
  "$py" - "$tmp/pts.txt" "$tmp/in.ply" <<'PY'
import random, struct, sys
# 1 M points spread over the mesh's bounding box (read from the binary PLY's vertex block).
data = open(sys.argv[2], "rb").read()
head, body = data.split(b"end_header\n", 1)
n = int([l for l in head.split(b"\n") if l.startswith(b"element vertex")][0].split()[2])
dbl = b"property double" in head
fmt, w = ("<3d", 24) if dbl else ("<3f", 12)
xs = [struct.unpack_from(fmt, body, i * w) for i in range(0, n, max(1, n // 5000))]
lo = [min(p[k] for p in xs) for k in range(3)]; hi = [max(p[k] for p in xs) for k in range(3)]
r = random.Random(1)
with open(sys.argv[1], "w") as f:
    for _ in range(1_000_000):
        f.write("%.9g %.9g %.9g\n" % tuple(lo[k] + r.random() * (hi[k] - lo[k]) for k in range(3)))
PY
  c0=$(server_cpu)
  t0=$(now); "$bin/acsmesh" query "$s" "$tmp/pts.txt" --batch 1048576 --server "$addr" -o "$tmp/q.txt"; t1=$(now)
  c1=$(server_cpu)
  echo "QueryMetric server CPU for 1 M points: $("$py" -c "print(f'{$c1 - $c0:.3f}')") s," \
    "$("$py" -c "print(f'{1 / ($c1 - $c0):.2f}')") M points per CPU second"
  q_s=$(secs "$t0" "$t1")
  echo "QueryMetric of 1 M points through the CLI client: ${q_s} s," \
    "$("$py" -c "print(f'{1.0 / $q_s:.2f}')") M points/s (incl. text parsing and printing)"
  grep "QueryMetric" "$tmp/server.log" | tail -1
done
