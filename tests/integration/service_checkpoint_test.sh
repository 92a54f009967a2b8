#!/usr/bin/env bash
# --state-dir on one real acsmesh-server (docs/checkpoints.md): after kill -9 and a restart
# every session is back with the same versions, metric, control space and result, and Remesh
# gives the same mesh; a kill -9 at each step of a checkpoint write (fault injection) leaves the
# previous or the new state, loadable; corrupt and foreign entries are reported and skipped;
# expired sessions are removed at start; closing removes the session's directory.
# Usage: service_checkpoint_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
drive() { "$py" "$root/tests/integration/checkpoint_client.py" "$addr" - "$@"; }
state=$tmp/state
same() { "$py" -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1])) == json.load(open(sys.argv[2])) else 1)" "$1" "$2"; }
field() { json "$1" "j.get('$2')"; }
kill9() {  # kill9: SIGKILL the server and reap it
  kill -KILL "$server_pid"
  wait "$server_pid" 2>/dev/null
}

start_server --state-dir "$state"
s1=$(drive setup "$data/fandisk.off")
check "setup session" grep -qxE '[0-9a-f]{32}' <<<"$s1"
s2=$(drive empty)
drive snapshot "$s1" >"$tmp/s1.json"
drive snapshot "$s2" >"$tmp/s2.json"
check "snapshot has a result and a control space" test "$(json "$tmp/s1.json" "'download_sha' in j and 'acs_sha' in j and j['control_space_version']")" = 2
check "manifest and parts on disk" test -s "$state/$s1/manifest.json" -a -f "$state/$s1/lock"
check "no token or temporary file left" test -z "$(find "$state" -name '.tmp-*')"

# -- kill -9 and restart: nothing lost ------------------------------------------------------
kill9
start_server --state-dir "$state"
check "restart logs two restored sessions" grep -q "2 sessions restored" "$tmp/server.log"
drive snapshot "$s1" >"$tmp/s1b.json"
check "full session back: versions, metric, control space, result" same "$tmp/s1.json" "$tmp/s1b.json"
drive snapshot "$s2" >"$tmp/s2b.json"
check "empty session back with its parameters" same "$tmp/s2.json" "$tmp/s2b.json"
drive remesh "$s1" >"$tmp/r1.json"
check "remesh after restore gives the same result" test \
  "$(field "$tmp/r1.json" result_sha)" = "$(field "$tmp/s1.json" download_sha)"

# -- kill -9 at each step of a write: the previous or the new state ------------------------
for point in part-half parts-renamed manifest-written manifest-renamed; do
  drive snapshot "$s1" >"$tmp/pre.json"
  kill9
  export ACSMESH_CHECKPOINT_CRASH_AT=$point
  start_server --state-dir "$state"
  unset ACSMESH_CHECKPOINT_CRASH_AT
  drive add "$s1" >/dev/null 2>&1
  wait "$server_pid" 2>/dev/null
  check "$point: the server was killed in the write" test $? -eq 137
  start_server --state-dir "$state"
  drive snapshot "$s1" >"$tmp/post.json"
  check "$point: the session loads" test -n "$(field "$tmp/post.json" control_space_version)"
  if [ "$point" = manifest-renamed ]; then
    check "$point: the new state" test \
      "$(field "$tmp/post.json" control_space_version)" -eq $(($(field "$tmp/pre.json" control_space_version) + 1))
  else
    check "$point: the previous state, bit for bit" same "$tmp/pre.json" "$tmp/post.json"
  fi
  # The next change works on whatever was restored.
  drive add "$s1" >/dev/null
  check "$point: the session takes changes again" test $? -eq 0
done
check "no restore was skipped so far" test "$(grep -c restore-skipped "$tmp/server.log")" -eq 0

# -- corrupt and foreign entries: reported, skipped, left alone ------------------------------
drive snapshot "$s1" >"$tmp/pre.json"
kill9
bad1=0123456789abcdef0123456789abcdef
bad2=fedcba9876543210fedcba9876543210
cp -r "$state/$s1" "$state/$bad1"
sed -i 's/"generation"/"generatiom"/' "$state/$bad1/manifest.json"
cp -r "$state/$s1" "$state/$bad2"
sed -i "s/$s1/$bad2/" "$state/$bad2/manifest.json"  # right id, but now the checksum fails
echo "not ours" >"$state/README.txt"
mkdir "$state/lost+found"
start_server --state-dir "$state"
check "corrupt manifest reported" grep -q "restore-skipped.*$bad1.*checksum" "$tmp/server.log"
check "edited manifest reported" grep -q "restore-skipped.*$bad2" "$tmp/server.log"
check "foreign file reported" grep -q "restore-skipped.*README.txt.*foreign" "$tmp/server.log"
check "foreign entries left alone" test -f "$state/README.txt" -a -d "$state/lost+found" -a -d "$state/$bad1"
drive snapshot "$s1" >"$tmp/post.json"
check "good session unaffected" same "$tmp/pre.json" "$tmp/post.json"
"$py" "$root/tests/integration/checkpoint_client.py" "$addr" - get "$bad1" >"$tmp/g.txt" 2>/dev/null
check "corrupt session: NOT_FOUND" grep -qx NOT_FOUND "$tmp/g.txt"
rm -rf "$state/$bad1" "$state/$bad2" "$state/README.txt" "$state/lost+found"

# A corrupt part (flipped byte in the control space) is caught by the manifest's CRC-32.
kill9
acs=$(ls "$state/$s1"/control-space-*.acs)
cp -r "$state/$s1" "$tmp/s1.backup"
printf '\xff' | dd of="$acs" bs=1 seek=100 conv=notrunc status=none
start_server --state-dir "$state"
check "corrupt part reported" grep -q "restore-skipped.*$s1.*CRC-32" "$tmp/server.log"
kill9
rm -rf "${state:?}/$s1" && cp -r "$tmp/s1.backup" "$state/$s1"

# -- expiry at start, close ------------------------------------------------------------------
touch -d '2 hours ago' "$state/$s2/lock"
start_server --state-dir "$state" --session-ttl 3600
check "expired session removed at start" test ! -e "$state/$s2"
check "start log counts it" grep -q "1 expired removed" "$tmp/server.log"
drive snapshot "$s1" >"$tmp/post.json"
check "the other session restored" test "$(field "$tmp/post.json" has_mesh)" = True
"$bin" session close "$s1" --server "$addr" >/dev/null
check "close exit 0" test $? -eq 0
check "close removes the directory" test ! -e "$state/$s1"
check "state dir holds nothing else" test -z "$(ls -A "$state")"

# Bad --state-dir: a clear error at start, not at the first call.
touch "$tmp/file"
"$server_bin" --listen 127.0.0.1:0 --state-dir "$tmp/file/x" 2>"$tmp/e.txt"
check "unusable --state-dir: exit non-zero" test $? -ne 0
check "unusable --state-dir: named" grep -q -- "--state-dir" "$tmp/e.txt"
finish
