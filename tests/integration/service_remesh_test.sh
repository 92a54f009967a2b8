#!/usr/bin/env bash
# `acsmesh remesh --server` against the real acsmesh-server: the same mesh as the in-process
# pipeline (same counts, coordinates equal up to float32 on the wire), the report, and the
# service-mode errors. Compared as sets of oriented triangles, since Draco reorders elements. Usage: service_remesh_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
start_server

"$bin" remesh "$data/fandisk.off" -o "$tmp/local.obj" --quiet --no-quality >/dev/null
check "in-process remesh exit 0" test $? -eq 0
"$bin" remesh "$data/fandisk.off" -o "$tmp/remote.obj" --server "$addr" --quiet \
  --report "$tmp/remote.json" >"$tmp/remote.txt"
check "remesh --server exit 0" test $? -eq 0
check "remote result says via" grep -q "via $addr" "$tmp/remote.txt"
# Whether two OBJ files hold the same mesh. Draco may reorder vertices and faces: compared as
# sorted oriented triangles of float32-rounded corners.
same_mesh() {
  "$py" - "$1" "$2" <<'PY'
import sys
def load(p):
    v, f = [], []
    for line in open(p):
        t = line.split()
        if t and t[0] == "v": v.append(tuple(map(float, t[1:4])))
        if t and t[0] == "f": f.append(tuple(int(x.split("/")[0]) for x in t[1:]))
    return v, f
(v0, f0), (v1, f1) = load(sys.argv[1]), load(sys.argv[2])
assert len(v0) == len(v1) and len(f0) == len(f1), (len(v0), len(v1), len(f0), len(f1))
# Draco may reorder vertices and faces: compare oriented triangles of float32-rounded corners.
import struct
f32 = lambda p: tuple(struct.unpack("3f", struct.pack("3f", *p)))
def triangles(v, f):
    out = []
    for t in f:
        c = [f32(v[i - 1]) for i in t]
        k = c.index(min(c))
        out.append(tuple(c[k:] + c[:k]))  # same orientation, canonical first corner
    return sorted(out)
assert triangles(v0, f0) == triangles(v1, f1), "the meshes differ"
print("same mesh")
PY
}

same_mesh "$tmp/local.obj" "$tmp/remote.obj"
check "service and in-process give the same mesh" test $? -eq 0
check "remote report has the quality figures" test \
  "$(json "$tmp/remote.json" "j['metric_length']['share_in_range'] > 0.9 and j['vertices'] > 0")" = True
check "remote report sampled 100000 points per direction (+ vertices)" test \
  "$(json "$tmp/remote.json" "j['hausdorff']['samples_forward'] == 100000 + j['vertices']")" = True

# With a tolerance too: the service sizes its control space as the in-process pipeline does
# (decision 0004), so the meshes are the same.
"$bin" remesh "$data/fandisk.off" -o "$tmp/local_h.obj" --hausdorff 1e-3 --quiet --no-quality \
  >/dev/null
"$bin" remesh "$data/fandisk.off" -o "$tmp/remote_h.obj" --hausdorff 1e-3 --server "$addr" \
  --quiet --report "$tmp/remote_h.json" >/dev/null 2>"$tmp/remote_h_stderr.txt"
check "remesh --server --hausdorff exit 0" test $? -eq 0
check "--hausdorff: the server's report states the request and that it was kept" test \
  "$(json "$tmp/remote_h.json" "j['hausdorff']['requested'] == 1e-3 and j['hausdorff']['within_requested']")" = True
check "--hausdorff: no tolerance warning when it was kept" \
  test "$(grep -c 'beyond the requested' "$tmp/remote_h_stderr.txt")" = 0
same_mesh "$tmp/local_h.obj" "$tmp/remote_h.obj"
check "--hausdorff: service and in-process give the same mesh" test $? -eq 0

# --quality-samples sets how many points each Remesh samples, nothing else.
default_addr=$addr
start_server --quality-samples 5000
"$bin" remesh "$data/fandisk.off" -o "$tmp/few.obj" --server "$addr" --quiet \
  --report "$tmp/few.json" >/dev/null
check "--quality-samples 5000: 5000 points per direction (+ vertices)" test \
  "$(json "$tmp/few.json" "j['hausdorff']['samples_forward'] == 5000 + j['vertices']")" = True
check "--quality-samples: the same mesh" cmp -s "$tmp/few.obj" "$tmp/remote.obj"
addr=$default_addr

"$bin" remesh "$data/fandisk.off" -o "$tmp/x.obj" --server "$addr" --layers 3 2>"$tmp/e.txt" >/dev/null
check "service-fixed parameter refused (exit 1)" test $? -eq 1
check "refusal names the flag" grep -q -- "--layers" "$tmp/e.txt"
"$bin" remesh "$data/fandisk.off" -o "$tmp/x.obj" --server "$addr" --curvature-ratio 0 2>/dev/null
check "bad parameter refused before any call (exit 2)" test $? -eq 2

# QueryMetric answers a large call in chunks of 65 536 points through reused buffers: one call
# of 70 000 points (two chunks, under the default cap) equals 70 calls of 1 000, frames too.
q=$("$bin" session create --server "$addr" --id-only)
"$bin" upload "$q" "$data/fandisk.off" --server "$addr" >/dev/null
"$bin" build-acs "$q" --server "$addr" >/dev/null
"$py" -c "
import random
r = random.Random(3)
for _ in range(70000): print(*(r.uniform(-1.5, 1.5) for _ in range(3)))" >"$tmp/p70k.txt"
"$bin" query "$q" "$tmp/p70k.txt" --frames --batch 70000 --server "$addr" >"$tmp/q_one.txt"
check "one 70 000-point query exit 0" test $? -eq 0
"$bin" query "$q" "$tmp/p70k.txt" --frames --batch 1000 --server "$addr" >"$tmp/q_many.txt"
check "one call across chunks equals 70 calls of 1 000" cmp -s "$tmp/q_one.txt" "$tmp/q_many.txt"
check "70 000 answers" test "$(grep -c . "$tmp/q_one.txt")" -ge 70000
finish
