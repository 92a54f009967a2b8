#!/usr/bin/env bash
# Two real acsmesh-server processes sharing one --state-dir (docs/checkpoints.md): a session
# made on A is found by B after A is killed (-9), with the same control space (QueryMetric
# results equal) and the same Remesh result; only its owner's token finds it; a change on one
# replica is seen by the other; the session's lock keeps a call out while another holds it;
# a close on one replica is a NOT_FOUND on the other; a CreateSession proposing the id of a
# session that lives only in the shared directory is ALREADY_EXISTS and changes none of its files.
# Usage: service_checkpoint_replicas_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
printf 'aaaaaaaaaaaaaaaaaaaaaaaa alice\nbbbbbbbbbbbbbbbbbbbbbbbb bob\n' >"$tmp/tokens"
alice=aaaaaaaaaaaaaaaaaaaaaaaa
bob=bbbbbbbbbbbbbbbbbbbbbbbb
drive() {  # drive ADDR TOKEN CMD ARG [DEADLINE]
  "$py" "$root/tests/integration/checkpoint_client.py" "$@"
}
same() { "$py" -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1])) == json.load(open(sys.argv[2])) else 1)" "$1" "$2"; }
field() { json "$1" "j.get('$2')"; }
state=$tmp/state

start_server --state-dir "$state" --tokens-file "$tmp/tokens"
a=$addr a_pid=$server_pid
start_server --state-dir "$state" --tokens-file "$tmp/tokens"
b=$addr

s=$(drive "$a" $alice setup "$data/fandisk.off")
check "session created on A" grep -qxE '[0-9a-f]{32}' <<<"$s"
drive "$a" $alice snapshot "$s" >"$tmp/on_a.json"
check "the token is not in the state directory" test -z "$(grep -rl $alice "$state")"
kill -KILL "$a_pid" 2>/dev/null
wait "$a_pid" 2>/dev/null

drive "$b" $alice snapshot "$s" >"$tmp/on_b.json"
check "B finds A's session: same versions, metric, control space, result" same "$tmp/on_a.json" "$tmp/on_b.json"
check "B loaded it from the directory" grep -q "loaded session $s" "$tmp/server.log"
drive "$b" $alice remesh "$s" >"$tmp/r_b.json"
check "remesh on B gives A's result" test "$(field "$tmp/r_b.json" result_sha)" = "$(field "$tmp/on_a.json" download_sha)"
drive "$b" $bob get "$s" >"$tmp/g.txt" 2>/dev/null
check "another token: NOT_FOUND on B" grep -qx NOT_FOUND "$tmp/g.txt"

# A replacement replica restores it at start; a change there is seen by B (reload).
start_server --state-dir "$state" --tokens-file "$tmp/tokens"
c=$addr
drive "$c" $alice add "$s" >"$tmp/v.txt"
check "change on the replacement" test "$(cat "$tmp/v.txt")" -eq 3
drive "$c" $alice snapshot "$s" >"$tmp/on_c.json"
drive "$b" $alice snapshot "$s" >"$tmp/on_b2.json"
check "B sees the replacement's change (same metric)" same "$tmp/on_c.json" "$tmp/on_b2.json"
check "B reloaded it" grep -q "reloaded session $s" "$tmp/server.log"

# A CreateSession on B proposing (x-session-id) the id of a session that B does not hold but
# the shared directory does (made on C; by the same token or another) is ALREADY_EXISTS, and
# the session's files are left as they were.
s3=$(drive "$c" $alice empty)
drive "$c" $alice snapshot "$s3" >"$tmp/s3_before.json"
sums() { (cd "$state/$s3" && sha256sum -- * | sort); }
sums >"$tmp/s3_sums_before.txt"
propose() {  # propose ADDR TOKEN ID: the status code name of a CreateSession proposing ID
  "$py" -c "
import sys, grpc, acsmesh_client
from acsmesh_client import pb
c = acsmesh_client.Client(sys.argv[1], token=sys.argv[2])
try:
    r = c.stub.CreateSession(pb.CreateSessionRequest(parameters=pb.SessionParameters(gradation=2.5)),
                             metadata=c._md(sys.argv[3]), timeout=30)
    print('OK', r.id)
except grpc.RpcError as e:
    print(e.code().name, e.details())" "$@"
}
propose "$b" $bob "$s3" >"$tmp/p_bob.txt"
propose "$b" $alice "$s3" >"$tmp/p_alice.txt"
cat "$tmp/p_bob.txt" "$tmp/p_alice.txt"
check "another token proposes an id only in the directory: ALREADY_EXISTS" grep -q "^ALREADY_EXISTS .*$s3" "$tmp/p_bob.txt"
check "the owner proposes it on another replica: ALREADY_EXISTS" grep -q "^ALREADY_EXISTS" "$tmp/p_alice.txt"
sums >"$tmp/s3_sums_after.txt"
check "the existing session's files are unchanged (SHA-256 of each)" cmp -s "$tmp/s3_sums_before.txt" "$tmp/s3_sums_after.txt"
check "no temporary entry left in the directory" test -z "$(find "$state" -maxdepth 1 -name '.tmp-*')"
drive "$b" $bob get "$s3" >"$tmp/g3.txt" 2>/dev/null
check "the refused create left nothing for the other token on B" grep -qx NOT_FOUND "$tmp/g3.txt"
drive "$b" $alice snapshot "$s3" >"$tmp/s3_b.json"
check "the owner finds the original session on B (its parameters)" same "$tmp/s3_before.json" "$tmp/s3_b.json"

# While something holds the session's lock no replica runs a call on it.
"$py" -c "
import fcntl, sys, time
f = open(sys.argv[1])
fcntl.flock(f, fcntl.LOCK_EX)
print('locked', flush=True)
time.sleep(60)" "$state/$s/lock" >"$tmp/holder.txt" 2>&1 &
holder=$!
for _ in $(seq 100); do grep -q locked "$tmp/holder.txt" && break; sleep 0.1; done
drive "$b" $alice snapshot "$s" 3 >"$tmp/busy.txt" 2>/dev/null
check "call while the lock is held fails (deadline or UNAVAILABLE)" grep -qxE "DEADLINE_EXCEEDED|UNAVAILABLE" "$tmp/busy.txt"
kill "$holder"
wait "$holder" 2>/dev/null
drive "$b" $alice snapshot "$s" >"$tmp/free.txt"
check "once released the call runs" same "$tmp/on_c.json" "$tmp/free.txt"

"$bin" session close "$s" --server "$b" --token-file <(echo $alice) >/dev/null
check "close on B" test $? -eq 0
check "the directory is gone" test ! -e "$state/$s"
drive "$c" $alice get "$s" >"$tmp/g2.txt" 2>/dev/null
check "closed on B: NOT_FOUND on the replacement" grep -qx NOT_FOUND "$tmp/g2.txt"
finish
