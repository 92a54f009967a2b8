#!/usr/bin/env bash
# Hostile and bad input through the real server (docs/reliability.md, "Hostile input"): broken
# upload streams, random bytes as every format, bad meshes, parameters at and past every bound,
# non-SPD sources, oversized queries, foreign/expired/random session ids. Each case checks the
# status and message; reference sessions of two tokens are checksummed before and after, and
# the server's peak memory must stay within its budget plus a fixed allowance.
# Usage: service_hostile_test.sh ACSMESH_BINARY TEST_DATA_DIR  (rows go to $HOSTILE_ROWS if set)
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
export BUDGET=$((64 << 20)) QCAP=20000 SCAP=1000 MAX_FACES=200000 TRANSPORT=$((64 << 20))
printf 'aaaaaaaaaaaaaaaaaaaaaaaa alice\nbbbbbbbbbbbbbbbbbbbbbbbb bob\n' >"$tmp/tokens"
start_server --tokens-file "$tmp/tokens" --memory-budget "$BUDGET" --max-upload-bytes $((128 << 20)) \
  --max-query-points "$QCAP" --max-sources-per-call "$SCAP" --max-mesh-faces "$MAX_FACES" \
  --transport-memory "$TRANSPORT" --log-format json
main_addr=$addr main_pid=$server_pid
start_server --session-ttl 1
"$py" "$(dirname "$0")/service_hostile.py" "$main_addr" "$addr" "$main_pid" "$data" \
  aaaaaaaaaaaaaaaaaaaaaaaa bbbbbbbbbbbbbbbbbbbbbbbb "${HOSTILE_ROWS:-$tmp/rows.md}" >"$tmp/out.txt" 2>&1
rc=$?
cat "$tmp/out.txt"
check "every hostile case gave its documented status" test "$rc" -eq 0
check "hostile suite ran to its summary" grep -q "^hostile: .* 0 failed" "$tmp/out.txt"
check "server alive" kill -0 "$main_pid"
check "no forged line in the text log (the session id is escaped)" bash -c "! grep -q '^FORGED' '$tmp/server.log'"
check "no crash or internal error in the server log" bash -c "! grep -qE 'status.{0,3}INTERNAL|status.{0,3}UNKNOWN|terminate called|Segmentation' '$tmp/server.log'"
finish
