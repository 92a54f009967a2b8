#!/usr/bin/env bash
# The Python client (client/python, modules generated from proto/ into build/python) against
# the real server: the simulation example (incremental adaptation), protocol order and health.
# Usage: service_python_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH="$(dirname "$bin")/../python:$root/client/python"
start_server

"$py" "$root/client/python/examples/simulation_loop.py" "$addr" "$data/fandisk.off" >"$tmp/ex.txt" 2>&1
check "example runs" test $? -eq 0
cat "$tmp/ex.txt"
# Incremental adaptation: the spot gets the asked size (the intersection of the previous field
# with the sources) and many more vertices; far away the mesh stays within 10 %.
check "example: the metric at the spot is the asked size" "$py" -c "
import re, sys
b, a, h = map(float, re.search(r'size at the spot: (\S+) -> (\S+) \(asked (\S+)\)', open('$tmp/ex.txt').read()).groups())
sys.exit(0 if a <= 1.02 * h and a >= 0.5 * h and h < b else 1)"
check "example: finer near the spot" "$py" -c "
import re, sys
n0, n1 = map(int, re.search(r'near the spot: (\d+) -> (\d+)', open('$tmp/ex.txt').read()).groups())
sys.exit(0 if n1 > 2 * n0 else 1)"
check "example: unchanged far away" "$py" -c "
import re, sys
f0, f1 = map(int, re.search(r'far from the spot: (\d+) -> (\d+)', open('$tmp/ex.txt').read()).groups())
sys.exit(0 if abs(f1 - f0) <= 0.1 * f0 else 1)"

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
assert code(lambda: list(c.remesh(s.id))) == grpc.StatusCode.FAILED_PRECONDITION  # no field
drc = c.download(s.id)
assert drc[:5] == b"DRACO"
c.build_control_space(s.id)
q = c.query(s.id, [0, 0, 0, 0.1, 0.1, 0.1], frames=True)
assert len(q.tensors) == 12 and len(q.sizes) == 6 and len(q.directions) == 18
# More points than the server takes in one call (--max-query-points 131072) go in batches,
# joined in order; a ragged list still reaches the server, which names the problem.
pts = [0.001 * (i % 97) for i in range(3 * 140000)]
big = c.query(s.id, pts)
assert len(big.tensors) == 6 * 140000, len(big.tensors)
few = c.query(s.id, pts[:3 * 70], frames=True, batch=16)
one = c.query(s.id, pts[:3 * 70], frames=True, batch=1000)
assert list(few.tensors) == list(one.tensors) == list(big.tensors[:6 * 70])
assert list(few.sizes) == list(one.sizes) and list(few.directions) == list(one.directions)
assert code(lambda: c.query(s.id, pts[:4])) == grpc.StatusCode.INVALID_ARGUMENT
events = list(c.remesh(s.id, result_format=pb.MESH_FORMAT_OBJ))
assert events[0].HasField("progress") and events[-1].HasField("report"), events[-1]
obj = b"".join(e.mesh_chunk.data for e in events if e.HasField("mesh_chunk"))
assert obj.count(b"\nf ") + obj.startswith(b"f ") == events[-1].report.faces > 0
assert code(lambda: list(c.remesh(s.id, max_iterations=-1))) == grpc.StatusCode.INVALID_ARGUMENT
print("python ok")
PY
grep -q "python ok" "$tmp/py.txt" || cat "$tmp/py.txt"
check "python protocol checks" grep -q "python ok" "$tmp/py.txt"
finish
