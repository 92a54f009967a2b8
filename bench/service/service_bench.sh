#!/usr/bin/env bash
# End-to-end figures of the service path on loopback, in one run: remesh through the server vs
# in-process on the same mesh (overhead), upload throughput and Draco vs binary PLY bytes for
# the same mesh, and QueryMetric throughput for 1 M points through the CLI client.
# Usage: [REPEAT=N] bench/service/service_bench.sh BUILD_DIR MESH [MESH...]   (BUILD_DIR with the
# server; REPEAT alternating remesh pairs per mesh, medians reported, default 1)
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
  # REPEAT pairs, in-process and service alternating so that a change of load hits both; the
  # medians are the figures.
  : >"$tmp/pairs.txt"
  for _ in $(seq "${REPEAT:-1}"); do
    t0=$(now); local_cpu=$(cpu_of "$bin/acsmesh" remesh "$mesh" -o "$tmp/local.obj" --quiet); t1=$(now)
    c0=$(server_cpu)
    client_cpu=$(cpu_of "$bin/acsmesh" remesh "$mesh" -o "$tmp/remote.obj" --server "$addr" --quiet)
    t2=$(now); c1=$(server_cpu)
    echo "$(secs "$t0" "$t1") $(secs "$t1" "$t2") $local_cpu $client_cpu $("$py" -c "print($c1 - $c0)")" \
      >>"$tmp/pairs.txt"
  done
  "$py" - "$tmp/pairs.txt" <<'PY'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
med = [statistics.median(c) for c in zip(*rows)]
lw, rw, lc, cc, sc = med
print(f"remesh in-process {lw:.3f} s, through the service {rw:.3f} s (both with the quality "
      f"report; median of {len(rows)}), overhead {100 * (rw / lw - 1):.1f} %")
print(f"  CPU: in-process {lc:.3f} s, service {cc + sc:.3f} s (client {cc:.3f} s + server "
      f"{sc:.3f} s), overhead {100 * ((cc + sc) / lc - 1):.1f} %")
for r in rows:
    print(f"  pair: in-process {r[0]:.3f} s, service {r[1]:.3f} s ({100 * (r[1] / r[0] - 1):+.1f} %)")
PY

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
