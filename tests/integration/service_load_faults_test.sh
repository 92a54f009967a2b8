#!/usr/bin/env bash
# Load and faults against the real server on loopback (docs/reliability.md, "Load", "Faults"):
# LOAD_CLIENTS (32) clients × LOAD_SESSIONS (2) sessions repeating the full upload–build–
# sources–remesh–query–download–close cycle for LOAD_SECONDS (40) in LOAD_ROUNDS (4) rounds:
# zero failed calls, the results equal the sequential ones, no RSS growth after the sessions
# close; then disconnects mid-upload/mid-download, cancel and deadline during Remesh, and a
# SIGTERM under load (health NOT_SERVING first, calls end OK/UNAVAILABLE/CANCELLED, exit 0
# within the grace period). Every loop is bounded. Figures go to $LOAD_FIGURES (JSON) if set.
# Usage: service_load_faults_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
script=$(dirname "$0")/service_load_faults.py
export LOAD_CLIENTS=${LOAD_CLIENTS:-32} LOAD_SESSIONS=${LOAD_SESSIONS:-2}
export LOAD_SECONDS=${LOAD_SECONDS:-40} LOAD_ROUNDS=${LOAD_ROUNDS:-4}
figures=${LOAD_FIGURES:-$tmp/figures}

start_server --worker-threads 128 --max-sessions 512
"$py" "$script" load "$addr" "$server_pid" "$data" "$figures.load.json"
check "load: no failed call, same results, no growth" test $? -eq 0

"$py" "$script" faults "$addr" "$server_pid" "$data" "$figures.faults.json" "$tmp/server.log"
check "faults: disconnects, cancel, deadline survived" test $? -eq 0
check "server alive after load and faults" kill -0 "$server_pid"

export DRAIN_DELAY=1 GRACE=5
start_server --worker-threads 64 --drain-delay "$DRAIN_DELAY" --grace-period "$GRACE"
t0=$(date +%s.%N)
"$py" "$script" sigterm "$addr" "$server_pid" "$data" "$figures.sigterm.json"
check "sigterm: NOT_SERVING first, calls end cleanly" test $? -eq 0
wait "$server_pid"
rc=$?
t1=$(date +%s.%N)
check "SIGTERM: server exits 0" test "$rc" -eq 0
echo "server exited $rc; the sigterm phase took $("$py" -c "print(round($t1 - $t0, 1))") s"
check "no crash or internal error in the server log" \
  bash -c "! grep -qE 'status.{0,3}INTERNAL|status.{0,3}UNKNOWN|terminate called|Segmentation' '$tmp/server.log'"
finish
