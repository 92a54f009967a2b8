#!/usr/bin/env bash
# The Python client (client/python, modules generated from proto/ into build/python) against
# the real server: the simulation example, Remesh pending, protocol order and health.
# Usage: service_python_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
start_server

"$py" "$root/client/python/examples/simulation_loop.py" "$addr" "$data/fandisk.off" >"$tmp/ex.txt" 2>&1
check "example runs" test $? -eq 0
check "example: Remesh is reported as pending" grep -q "remesh: UNIMPLEMENTED" "$tmp/ex.txt"
check "example: finer after the source" "$py" -c "
import re, sys
b, a = map(float, re.search(r'size at the centre: (\S+) -> (\S+)', open('$tmp/ex.txt').read()).groups())
sys.exit(0 if a < b else 1)"

"$py" - "$addr" "$data/cylinder.obj" >"$tmp/py.txt" 2>&1 <<'PY'
import sys, grpc
import acsmesh_client
from acsmesh_client import pb
import health_pb2, health_pb2_grpc
c = acsmesh_client.Client(sys.argv[1])
h = health_pb2_grpc.HealthStub(c.channel).Check(health_pb2.HealthCheckRequest(service="acsmesh.v1.Remesher"))
assert h.status == health_pb2.HealthCheckResponse.SERVING, h
s = c.create_session()
def code(f):
    try:
        f()
    except grpc.RpcError as e:
        return e.code()
    return grpc.StatusCode.OK
# Upload whose first message lacks the header: FAILED_PRECONDITION.
no_header = lambda: c.stub.UploadMesh(iter([pb.UploadMeshRequest(data=b"abc")]), timeout=10)
assert code(no_header) == grpc.StatusCode.FAILED_PRECONDITION
assert code(lambda: list(c.remesh(s.id))) == grpc.StatusCode.FAILED_PRECONDITION  # no mesh
assert code(lambda: list(c.remesh("nope"))) == grpc.StatusCode.NOT_FOUND
data = open(sys.argv[2], "rb").read()
r = c.upload(s.id, data, chunk=1000)
assert r.summary.faces > 0 and r.received_bytes == len(data)
assert code(lambda: list(c.remesh(s.id))) == grpc.StatusCode.UNIMPLEMENTED  # pending
drc = c.download(s.id)
assert drc[:5] == b"DRACO"
c.build_control_space(s.id)
q = c.query(s.id, [0, 0, 0, 0.1, 0.1, 0.1], frames=True)
assert len(q.tensors) == 12 and len(q.sizes) == 6 and len(q.directions) == 18
print("python ok")
PY
grep -q "python ok" "$tmp/py.txt" || cat "$tmp/py.txt"
check "python protocol checks" grep -q "python ok" "$tmp/py.txt"
finish
