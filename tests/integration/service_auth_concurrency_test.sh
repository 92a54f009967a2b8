#!/usr/bin/env bash
# Bearer-token authentication (missing, invalid, another token's session) and 16 clients with
# their own sessions at once giving the same results as sequential runs.
# Usage: service_auth_concurrency_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
printf '# token owner\naaaaaaaaaaaaaaaaaaaaaaaa alice\nbbbbbbbbbbbbbbbbbbbbbbbb bob\n' >"$tmp/tokens"
echo aaaaaaaaaaaaaaaaaaaaaaaa >"$tmp/alice"
echo bbbbbbbbbbbbbbbbbbbbbbbb >"$tmp/bob"
echo cccccccccccccccccccccccc >"$tmp/mallory"
start_server --tokens-file "$tmp/tokens" --worker-threads 64
a=(--server "$addr")

"$bin" session create "${a[@]}" 2>"$tmp/e1.txt" >/dev/null
check "missing token: UNAUTHENTICATED" grep -q "UNAUTHENTICATED.*authorization" "$tmp/e1.txt"
"$bin" session create "${a[@]}" --token-file "$tmp/mallory" 2>"$tmp/e2.txt" >/dev/null
check "invalid token: UNAUTHENTICATED" grep -q "UNAUTHENTICATED.*not known" "$tmp/e2.txt"
s=$("$bin" session create "${a[@]}" --token-file "$tmp/alice" --id-only)
check "alice creates a session" test -n "$s"
"$bin" session get "$s" "${a[@]}" --token-file "$tmp/bob" 2>"$tmp/e3.txt" >/dev/null
check "bob cannot see alice's session: NOT_FOUND" grep -q NOT_FOUND "$tmp/e3.txt"
"$bin" upload "$s" "$data/cylinder.obj" "${a[@]}" --token-file "$tmp/bob" 2>"$tmp/e4.txt" >/dev/null
check "bob cannot upload into it" grep -q NOT_FOUND "$tmp/e4.txt"
"$bin" session close "$s" "${a[@]}" --token-file "$tmp/bob" 2>/dev/null >/dev/null
check "bob cannot close it" test $? -eq 1
"$bin" session list "${a[@]}" --token-file "$tmp/bob" >"$tmp/lb.json"
check "bob's list is empty" test "$(json "$tmp/lb.json" "len(j.get('sessions', []))")" -eq 0
"$bin" session get "$s" "${a[@]}" --token-file "$tmp/alice" >/dev/null
check "alice still has it" test $? -eq 0
"$bin" health "${a[@]}" >/dev/null
check "health needs no token" test $? -eq 0

# One client's whole job: session, upload, build, add a source, query a grid of points.
"$py" -c "
for i in range(5):
  for j in range(5):
    print(-0.4 + 0.2 * i, -0.4 + 0.2 * j, 0.1)" >"$tmp/grid.txt"
echo "0 0 0.1 0.01 0 0 0.01 0 0.01" >"$tmp/src.txt"
job() {  # job OUT
  local id
  id=$("$bin" session create "${a[@]}" --token-file "$tmp/alice" --id-only) &&
    "$bin" upload "$id" "$data/fandisk.off" "${a[@]}" --token-file "$tmp/alice" >/dev/null &&
    "$bin" build-acs "$id" "${a[@]}" --token-file "$tmp/alice" >/dev/null &&
    "$bin" sources add "$id" "$tmp/src.txt" "${a[@]}" --token-file "$tmp/alice" >/dev/null &&
    "$bin" query "$id" "$tmp/grid.txt" --frames "${a[@]}" --token-file "$tmp/alice" >"$1" &&
    "$bin" session close "$id" "${a[@]}" --token-file "$tmp/alice" >/dev/null
}
job "$tmp/seq.txt"
check "sequential job" test -s "$tmp/seq.txt"
jobs_pids=()
for k in $(seq 16); do
  job "$tmp/par$k.txt" &
  jobs_pids+=($!)
done
for p in "${jobs_pids[@]}"; do wait "$p"; done  # not a bare wait: the server is a child too
same=0
for k in $(seq 16); do cmp -s "$tmp/seq.txt" "$tmp/par$k.txt" && same=$((same + 1)); done
check "16 parallel clients = sequential ($same of 16 identical)" test "$same" -eq 16
"$bin" session list "${a[@]}" --token-file "$tmp/alice" >"$tmp/la.json"
check "the 16 sessions are closed" test "$(json "$tmp/la.json" "len(j['sessions'])")" -eq 1
check "server still up" kill -0 "$server_pid"
finish
