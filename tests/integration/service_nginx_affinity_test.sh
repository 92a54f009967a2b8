#!/usr/bin/env bash
# Session affinity through a real nginx (Debian) in front of three real acsmesh-server replicas
# on loopback, configured from docker/nginx/acsmesh.conf.template: every call of a session,
# its CreateSession included, reaches one replica; sessions spread over the replicas; without
# the x-session-id metadata calls land by chance (so the header is what routes); uploads over
# nginx's default body size and a streamed Remesh pass; clients try a session call once more on
# NOT_FOUND. Failover: service_nginx_failover_test.sh.
# Usage: service_nginx_affinity_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
source "$(dirname "$0")/nginx_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
skip_without_nginx
"$nginx_bin" -v 2>&1

for i in 1 2 3; do start_backend "$i"; done
start_nginx 1 2 3 || exit 1
check "nginx config from the shipped template" grep -q "hash \$http_x_session_id consistent" \
  "$tmp/nginx/acsmesh.conf"

# 12 sessions through the CLI (one process per call, each call its own connection).
methods=(CreateSession UploadMesh BuildControlSpace GetSession DownloadMesh CloseSession)
ids=()
ok=1
for n in $(seq 12); do
  id=$("$bin" session create --server "$proxy" --id-only) || ok=0
  ids+=("$id")
  "$bin" upload "$id" "$data/cylinder.obj" --server "$proxy" >/dev/null &&
    "$bin" build-acs "$id" --server "$proxy" >/dev/null &&
    "$bin" session get "$id" --server "$proxy" >/dev/null &&
    "$bin" download "$id" -o "$tmp/d$n.drc" --server "$proxy" >/dev/null &&
    "$bin" session close "$id" --server "$proxy" >/dev/null || ok=0
done
check "every session call through nginx succeeded" test "$ok" -eq 1
sticky=1
used=()
for id in "${ids[@]}"; do
  b=$(backend_of "$id")
  if [ -z "$b" ] || [ "${b// /}" != "$b" ] || [ "$(calls_on "$b" "$id")" -ne ${#methods[@]} ]; then
    echo "session $id: calls on replicas '$b'"
    sticky=0
  else
    used[$b]=1
  fi
done
check "all ${#methods[@]} calls of each session on one replica" test "$sticky" -eq 1
check "sessions spread over more than one replica (${#used[@]} of 3)" test "${#used[@]}" -ge 2

# Without x-session-id the hash key is empty: one fixed replica gets every such call, so the
# sessions that live elsewhere are NOT_FOUND. With the header all of them are found.
"$py" - "$proxy" >"$tmp/header.txt" 2>&1 <<'PY'
import sys, grpc
import acsmesh_client
from acsmesh_client import pb
c = acsmesh_client.Client(sys.argv[1])
ids = [c.create_session().id for _ in range(12)]
with_header = [c.get_session(i).id == i for i in ids]
def bare(i):
    try:
        c.stub.GetSession(pb.GetSessionRequest(session_id=i), timeout=10)
        return "OK"
    except grpc.RpcError as e:
        return e.code().name
without = [bare(i) for i in ids]
print("with header:", sum(with_header), "found; without:", without.count("OK"), "found,",
      without.count("NOT_FOUND"), "NOT_FOUND")
assert all(with_header) and without.count("NOT_FOUND") > 0
assert without.count("OK") + without.count("NOT_FOUND") == len(ids)
for i in ids:
    c.close_session(i)
print("header ok")
PY
cat "$tmp/header.txt"
check "the x-session-id header is what keeps sessions on their replica" grep -q "header ok" \
  "$tmp/header.txt"

# An upload far above nginx's default client_max_body_size (1m), in 64 KiB chunks.
"$py" - "$tmp/grid.obj" <<'PY'
import sys
n = 240
with open(sys.argv[1], "w") as f:
    for i in range(n):
        for j in range(n):
            f.write(f"v {i / n:.9f} {j / n:.9f} {0.05 * ((i * 7 + j * 3) % 11) / 11:.9f}\n")
    for i in range(n - 1):
        for j in range(n - 1):
            a = i * n + j + 1
            f.write(f"f {a} {a + n} {a + 1}\nf {a + 1} {a + n} {a + n + 1}\n")
PY
size=$(stat -c %s "$tmp/grid.obj")
id=$("$bin" session create --server "$proxy" --id-only)
"$bin" upload "$id" "$tmp/grid.obj" --server "$proxy" >"$tmp/up.json"
check "a $size-byte upload through nginx" test "$(json "$tmp/up.json" "j['received_bytes']")" = "$size"
"$bin" session close "$id" --server "$proxy" >/dev/null

# A streamed Remesh (progress events, result chunks, report) through nginx.
"$bin" remesh "$data/fandisk.off" -o "$tmp/fandisk.obj" --server "$proxy" --quiet \
  --report "$tmp/report.json" >/dev/null 2>"$tmp/remesh.err"
check "remesh --server through nginx" test $? -eq 0 -a -s "$tmp/fandisk.obj"
check "the remesh report came back" test "$(json "$tmp/report.json" "j['triangles'] > 0")" = True

# NOT_FOUND on a session call is tried once more (after a failover the new replica loads the
# session from the shared state); a session that is really gone still fails, after two tries.
gone=0123456789abcdef0123456789abcdef
"$bin" session get "$gone" --server "$proxy" >/dev/null 2>"$tmp/gone.err"
check "an unknown session still fails with NOT_FOUND" grep -q "NOT_FOUND" "$tmp/gone.err"
b=$(backend_of "$gone")
check "the C++ client tried it twice, on one replica" test -n "$b" -a "$(calls_on "${b%% *}" "$gone")" -eq 2
gone_py=fedcba9876543210fedcba9876543210
"$py" -c "
import sys, grpc, acsmesh_client
try:
    acsmesh_client.Client(sys.argv[1]).get_session(sys.argv[2])
except grpc.RpcError as e:
    sys.exit(0 if e.code() == grpc.StatusCode.NOT_FOUND else 1)
sys.exit(1)" "$proxy" "$gone_py"
check "the Python client gets NOT_FOUND" test $? -eq 0
b=$(backend_of "$gone_py")
check "the Python client tried it twice, on one replica" test -n "$b" -a "$(calls_on "${b%% *}" "$gone_py")" -eq 2

# The proposed id is the session's id; proposing it again is ALREADY_EXISTS; an id not of the
# server's form is refused, naming the metadata.
"$py" - "$proxy" >"$tmp/propose.txt" 2>&1 <<'PY'
import sys, grpc, acsmesh_client
from acsmesh_client import pb
c = acsmesh_client.Client(sys.argv[1])
def create(i):
    try:
        return c.stub.CreateSession(pb.CreateSessionRequest(), metadata=[("x-session-id", i)],
                                    timeout=10).id
    except grpc.RpcError as e:
        return e.code().name + ": " + e.details()
i = "00112233445566778899aabbccddeeff"
assert create(i) == i
again = create(i)
assert again.startswith("ALREADY_EXISTS"), again
bad = create("NOT-HEX")
assert bad.startswith("INVALID_ARGUMENT") and "x-session-id" in bad, bad
c.close_session(i)
print("proposals ok")
PY
cat "$tmp/propose.txt"
check "proposed ids: used, ALREADY_EXISTS when taken, INVALID_ARGUMENT when malformed" \
  grep -q "proposals ok" "$tmp/propose.txt"

# Failover cases (a shared --state-dir, kill -9 of a replica): service_nginx_failover_test.sh.
finish
