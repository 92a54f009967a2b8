#!/usr/bin/env bash
# Throughput of many small sessions through nginx (docker/nginx/acsmesh.conf.template) in front
# of 1 and then 2 acsmesh-server replicas on loopback, in one run. A session: create, upload a
# small mesh, build the control space, query 1000 points, close; WORKERS client threads (one
# channel each) run SESSIONS sessions. Each replica runs its engine on one thread, so two
# replicas can use two cores.
# Usage: bench/service/nginx_scaleout_bench.sh BUILD_DIR [SESSIONS=120] [WORKERS=8] [MESH]
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$1" && pwd)
sessions=${2:-120}
workers=${3:-8}
mesh=${4:-$root/tests/data/cylinder.obj}
source "$root/tests/integration/harness.bash" "$build/bin/acsmesh" "$root/tests/data"
source "$root/tests/integration/service_harness.bash"
source "$root/tests/integration/nginx_harness.bash"
export PYTHONPATH="$build/python:$root/client/python"
start_backend 1 --max-sessions 1024
start_backend 2 --max-sessions 1024
nproc_now=$(nproc)
echo "nginx: $("$nginx_bin" -v 2>&1); cores: $nproc_now; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "mesh: $(basename "$mesh"), $sessions sessions, $workers client threads"

drive() {  # drive LABEL: runs the sessions through $proxy and prints sessions/s
  "$py" - "$proxy" "$mesh" "$sessions" "$workers" "$1" <<'PY'
import sys, time, threading
import acsmesh_client
proxy, mesh, n, workers, label = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
data = open(mesh, "rb").read()
points = [c * 0.01 for c in range(3000)]
todo = list(range(n))
lock = threading.Lock()
errors = []
def worker():
    c = acsmesh_client.Client(proxy)
    while True:
        with lock:
            if not todo:
                return
            todo.pop()
        try:
            s = c.create_session()
            c.upload(s.id, data)
            c.build_control_space(s.id)
            c.query(s.id, points)
            c.close_session(s.id)
        except Exception as e:  # counted, not fatal: the figure says how many failed
            errors.append(repr(e)[:200])
threads = [threading.Thread(target=worker) for _ in range(workers)]
t0 = time.monotonic()
for t in threads: t.start()
for t in threads: t.join()
dt = time.monotonic() - t0
print(f"{label}: {n - len(errors)} sessions in {dt:.2f} s = {(n - len(errors)) / dt:.2f} sessions/s"
      f" ({len(errors)} failed{': ' + errors[0] if errors else ''})")
PY
}
start_nginx 1 || exit 1
drive "1 replica behind nginx "
first=$(grep -c 'method=CreateSession' "$tmp/backend-1.log")
stop_nginx
start_nginx 1 2 || exit 1
drive "2 replicas behind nginx"
echo "2-replica run: replica 1 served $(($(grep -c 'method=CreateSession' "$tmp/backend-1.log") - first))" \
  "sessions, replica 2 $(grep -c 'method=CreateSession' "$tmp/backend-2.log")"
