#!/usr/bin/env bash
# Drives the real acsmesh-server with the real CLI: every RPC's success path and the error
# paths of issue 6 (order, chunking, checksum, truncation, corrupt Draco, NaN, non-SPD, bad
# parameters, limits), then a SIGTERM drain.
# Usage: service_rpc_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
start_server --max-query-points 1000 --max-upload-bytes 8000000
a=(--server "$addr")

# -- success paths ---------------------------------------------------------------------------
"$bin" health "${a[@]}" >"$tmp/h.txt"
check "health SERVING" grep -qx SERVING "$tmp/h.txt"
"$bin" health "${a[@]}" --service acsmesh.v1.Remesher >/dev/null
check "service health SERVING" test $? -eq 0

"$bin" session create "${a[@]}" --gradation 1.8 >"$tmp/s.json"
check "create exit 0" test $? -eq 0
s=$(json "$tmp/s.json" "j['id']")
check "session id is 32 hex digits" grep -qxE '[0-9a-f]{32}' <<<"$s"
check "parameters kept" test "$(json "$tmp/s.json" "j['parameters']['gradation']")" = 1.8

"$bin" upload "$s" "$data/fandisk.off" "${a[@]}" >"$tmp/up.json"
check "upload OFF exit 0" test $? -eq 0
"$bin" info --json "$data/fandisk.off" >"$tmp/info.json"
check "upload summary = acsmesh info" test \
  "$(json "$tmp/up.json" "j['summary']['faces'], j['summary']['vertices']")" = \
  "$(json "$tmp/info.json" "str(j['faces']), str(j['vertices'])")"

"$bin" session get "$s" "${a[@]}" >"$tmp/g.json"
check "get: has_mesh" test "$(json "$tmp/g.json" "j['has_mesh'], j['mesh_version']")" = "True 1"
check "get: memory accounted" test "$(json "$tmp/g.json" "int(j['memory_bytes']) > 100000")" = True

"$bin" build-acs "$s" "${a[@]}" >"$tmp/b.json"
check "build exit 0" test $? -eq 0
check "build made leaves and sources" test \
  "$(json "$tmp/b.json" "int(j['statistics']['leaves']) > 1 and int(j['statistics']['face_sources']) > 1000")" = True

# A point inside the model, the field before, one isotropic source there finer than anything,
# and the field after: finer in every direction at the source.
echo "0 0 0" >"$tmp/p.txt"
"$bin" query "$s" "$tmp/p.txt" --frames "${a[@]}" >"$tmp/q0.txt"
check "query exit 0, 18 numbers" test "$(wc -w <"$tmp/q0.txt")" -eq 18
# The point file's other spellings (signs, a hex float, tabs, CRLF, comments, stdin) read as
# the same point; the printed numbers are the reply's doubles exactly (its JSON form).
printf '# the origin, spelt three ways\r\n+0.0e0 -0 0x0p+0 # signs and hex\r\n\r\n0\t0\t0\n' \
  | "$bin" query "$s" - "${a[@]}" >"$tmp/q_spelt.txt"
"$bin" query "$s" "$tmp/p.txt" "${a[@]}" >"$tmp/q_plain.txt"
"$bin" query "$s" "$tmp/p.txt" --json "${a[@]}" >"$tmp/q_json.txt"
check "spellings of the point give its metric, printed exactly" "$py" - "$tmp/q_spelt.txt" \
  "$tmp/q_plain.txt" "$tmp/q_json.txt" <<'PY'
import json, sys
rows = [[float(x) for x in line.split()] for line in open(sys.argv[1])]
plain = [float(x) for x in open(sys.argv[2]).read().split()]
reply = [float(x) for x in json.load(open(sys.argv[3]))["tensors"]]
sys.exit(0 if len(rows) == 2 and rows[0] == rows[1] == plain == reply else 1)
PY
printf '0 0 0\n# fine\n0 0 zz\n' >"$tmp/p_bad.txt"
"$bin" query "$s" "$tmp/p_bad.txt" "${a[@]}" >/dev/null 2>"$tmp/p_bad.err"
check "a word that is no number: exit 1" test $? -eq 1
check "a word that is no number: the error names it and its line" \
  grep -q "line 3: 'zz' is not a number" "$tmp/p_bad.err"
h1=$(awk '{print $7}' "$tmp/q0.txt")
hs=$("$py" -c "print($h1 / 4)")
echo "0 0 0 $hs 0 0 $hs 0 $hs" >"$tmp/src.txt"
"$bin" sources add "$s" "$tmp/src.txt" "${a[@]}" >"$tmp/add.json"
check "sources add exit 0" test $? -eq 0
check "sources add changed nodes, version 2" test \
  "$(json "$tmp/add.json" "int(j['nodes_changed']) > 0, j['control_space_version']")" = "True 2"
"$bin" query "$s" "$tmp/p.txt" --frames "${a[@]}" >"$tmp/q1.txt"
check "finer at the source" "$py" -c "
import sys
q=[float(x) for x in open('$tmp/q1.txt').read().split()]
sys.exit(0 if q[8] < $h1 and q[8] <= 1.5 * $hs else 1)"
# The intersection-update contract: an anisotropic source, rotated against the axes, finer than
# the field in one direction and coarser in another; the field queried at it afterwards is the
# intersection of the field queried there before with the source (lengths of 200 directions
# within 3 %; source and field before differ by far more in both directions).
echo "0 0.05 0" >"$tmp/pa.txt"
"$bin" query "$s" "$tmp/pa.txt" "${a[@]}" >"$tmp/qa0.txt"
"$py" - "$tmp/qa0.txt" "$tmp/srca.txt" <<'PY'
import math, sys
t = [float(x) for x in open(sys.argv[1]).read().split()]
h = min(t[0], t[3], t[5])  # a size of the field there (diagonal of the length form)
c, s = math.cos(0.5), math.sin(0.5)
# T = R diag(h/4, 3h, h/2) R^T, R a rotation by 0.5 rad about z; upper triangle xx xy xz yy yz zz.
a, b, z = h / 4, 3 * h, h / 2
open(sys.argv[2], "w").write("0 0.05 0 %r %r 0 %r 0 %r\n" % (
    c * c * a + s * s * b, c * s * (a - b), s * s * a + c * c * b, z))
PY
"$bin" sources add "$s" "$tmp/srca.txt" "${a[@]}" >/dev/null
"$bin" query "$s" "$tmp/pa.txt" "${a[@]}" >"$tmp/qa1.txt"
check "the field at an added source is its intersection with the field before" "$py" - \
  "$tmp/qa0.txt" "$tmp/srca.txt" "$tmp/qa1.txt" <<'PY'
import sys
import numpy as np
def length_form(v):
    xx, xy, xz, yy, yz, zz = v
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
def tensor(t):  # M = T^-2
    ti = np.linalg.inv(t)
    return ti @ ti
m0 = tensor(length_form([float(x) for x in open(sys.argv[1]).read().split()]))
ms = tensor(length_form([float(x) for x in open(sys.argv[2]).read().split()[3:]]))
m1 = tensor(length_form([float(x) for x in open(sys.argv[3]).read().split()]))
# Simultaneous reduction: in the eigenbasis P of M0^-1 Ms both are diagonal; keep the larger.
_, p = np.linalg.eig(np.linalg.solve(m0, ms))
p = np.real(p)
lam = np.maximum(np.einsum("ji,jk,ki->i", p, m0, p), np.einsum("ji,jk,ki->i", p, ms, p))
pinv = np.linalg.inv(p)
mi = pinv.T @ np.diag(lam) @ pinv
u = np.random.default_rng(1).normal(size=(200, 3))
u /= np.linalg.norm(u, axis=1)[:, None]
ratio = np.sqrt(np.einsum("ij,jk,ik->i", u, m1, u) / np.einsum("ij,jk,ik->i", u, mi, u))
src = np.sqrt(np.einsum("ij,jk,ik->i", u, ms, u) / np.einsum("ij,jk,ik->i", u, m0, u))
print(f"length ratio queried / intersection: {ratio.min():.4f}..{ratio.max():.4f}; "
      f"source / before: {src.min():.3f}..{src.max():.3f}")
sys.exit(0 if ratio.min() > 0.97 and ratio.max() < 1.03 and src.min() < 0.9 and src.max() > 1.1 else 1)
PY
# Frame form: sizes and orthonormal directions.
echo "0.1 0 0 $hs $hs $hs 1 0 0 0 1 0 0 0 1" >"$tmp/srcf.txt"
"$bin" sources add "$s" "$tmp/srcf.txt" --form frame "${a[@]}" >/dev/null
check "sources add (frame form) exit 0" test $? -eq 0

"$bin" export-acs "$s" -o "$tmp/c.acs" "${a[@]}" >/dev/null
check "export binary" test -s "$tmp/c.acs"
"$bin" export-acs "$s" -o "$tmp/c.vtu" --vtk "${a[@]}" >/dev/null
check "export vtk" grep -q UnstructuredGrid "$tmp/c.vtu"
"$bin" download "$s" -o "$tmp/in.obj" --format obj "${a[@]}" >/dev/null
"$bin" info --json "$tmp/in.obj" >"$tmp/in.json"
check "download input: same faces" test "$(json "$tmp/in.json" "j['faces']")" = "$(json "$tmp/info.json" "j['faces']")"
"$bin" download "$s" -o "$tmp/in.drc" "${a[@]}" >/dev/null
check "download Draco readable" "$bin" info "$tmp/in.drc"

"$bin" session set "$s" --gradation 1.5 "${a[@]}" >"$tmp/set.json"
check "set: control space stale" test "$(json "$tmp/set.json" "j['stale'], j['session']['control_space_stale']")" = "['control_space'] True"
"$bin" sources add "$s" "$tmp/src.txt" "${a[@]}" 2>"$tmp/e.txt" >/dev/null
check "sources on a stale field: FAILED_PRECONDITION" grep -q "FAILED_PRECONDITION.*BuildControlSpace" "$tmp/e.txt"

# Draco from Debian's own encoder.
draco_encoder -i "$data/suzanne.obj" -o "$tmp/suz.drc" >/dev/null 2>&1
"$bin" upload "$s" "$tmp/suz.drc" "${a[@]}" >"$tmp/upd.json"
check "upload draco_encoder file" test "$(json "$tmp/upd.json" "j['format'], int(j['summary']['faces']) > 100")" = "MESH_FORMAT_DRACO True"

"$bin" session list "${a[@]}" >"$tmp/l.json"
check "list has the session" test "$(json "$tmp/l.json" "[x['id'] for x in j['sessions']] == ['$s']")" = True

# -- error paths -----------------------------------------------------------------------------
expect() {  # expect NAME CODE PATTERN COMMAND...: exit 1 and stderr naming CODE and PATTERN
  local name=$1 code=$2 pattern=$3
  shift 3
  "$@" >/dev/null 2>"$tmp/err.txt"
  local rc=$?
  if [ $rc -eq 1 ] && grep -q "$code" "$tmp/err.txt" && grep -qi -- "$pattern" "$tmp/err.txt"; then
    passed=$((passed + 1))
  else
    echo "FAIL: $name (exit $rc): $(cat "$tmp/err.txt")"; failed=$((failed + 1))
  fi
}
e=$("$bin" session create "${a[@]}" --id-only)
expect "unknown session" NOT_FOUND "not found" "$bin" session get 0123456789abcdef0123456789abcdef "${a[@]}"
expect "build before upload" FAILED_PRECONDITION "UploadMesh first" "$bin" build-acs "$e" "${a[@]}"
expect "query before build" FAILED_PRECONDITION "BuildControlSpace first" "$bin" query "$e" "$tmp/p.txt" "${a[@]}"
expect "bad gradation" INVALID_ARGUMENT "gradation" "$bin" session create "${a[@]}" --gradation 0.5
expect "h_min > h_max" INVALID_ARGUMENT "h_min" "$bin" session set "$e" --h-min 2 --h-max 1 "${a[@]}"
expect "empty mask" INVALID_ARGUMENT "update_mask" "$bin" session set "$e" "${a[@]}"

"$py" - "$data/fandisk.off" "$tmp/big.off" <<'PY'
import sys
src = open(sys.argv[1]).read().split("\n", 1)
open(sys.argv[2], "w").write(src[0] + "\n" + ("# padding\n" * 150000) + src[1])
PY
expect "oversize chunk" INVALID_ARGUMENT "1 MiB" "$bin" upload "$e" "$tmp/big.off" --chunk-size 2000000 "${a[@]}"
"$bin" upload "$e" "$tmp/big.off" --chunk-size 1048576 "${a[@]}" >/dev/null
check "1 MiB chunks accepted" test $? -eq 0
expect "checksum mismatch" DATA_LOSS "CRC-32" "$bin" upload "$e" "$data/fandisk.off" --crc32 deadbeef "${a[@]}"
size=$(stat -c %s "$data/fandisk.off")
expect "truncated stream" INVALID_ARGUMENT "truncated" "$bin" upload "$e" "$data/fandisk.off" --declared-size $((size + 1000)) "${a[@]}"
expect "upload cap" RESOURCE_EXHAUSTED "max-upload-bytes" "$bin" upload "$e" "$data/fandisk.off" --declared-size 9000000 "${a[@]}"
"$py" - "$tmp/suz.drc" "$tmp/bad.drc" <<'PY'
import sys
b = bytearray(open(sys.argv[1], "rb").read())
for i in range(40, len(b), 7):
    b[i] ^= 0x5A
open(sys.argv[2], "wb").write(bytes(b))
PY
expect "corrupt Draco" INVALID_ARGUMENT "drc\|draco\|bad.drc" "$bin" upload "$e" "$tmp/bad.drc" "${a[@]}"
printf 'v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n' >"$tmp/nan.obj"
expect "NaN points" INVALID_ARGUMENT "nan\|finite" "$bin" upload "$e" "$tmp/nan.obj" "${a[@]}"
"$bin" upload "$e" "$data/fandisk.off" "${a[@]}" >/dev/null && "$bin" build-acs "$e" "${a[@]}" >/dev/null
echo "0 0 0 1 0 0 -1 0 1" >"$tmp/nonspd.txt"
expect "non-SPD tensor" INVALID_ARGUMENT "tensors" "$bin" sources add "$e" "$tmp/nonspd.txt" "${a[@]}"
echo "0 0 0 1 1 1 1 0 0 1 0 0 0 0 1" >"$tmp/nonortho.txt"
expect "non-orthonormal directions" INVALID_ARGUMENT "orthonormal" "$bin" sources add "$e" "$tmp/nonortho.txt" --form frame "${a[@]}"
echo "nan 0 0" >"$tmp/nanp.txt"
expect "NaN query point" INVALID_ARGUMENT "NaN" "$bin" query "$e" "$tmp/nanp.txt" "${a[@]}"
"$py" -c "print('\n'.join('0 0 0' for _ in range(1001)))" >"$tmp/many.txt"
expect "query cap" RESOURCE_EXHAUSTED "max-query-points" "$bin" query "$e" "$tmp/many.txt" --batch 5000 "${a[@]}"
"$bin" query "$e" "$tmp/many.txt" --batch 1000 "${a[@]}" >"$tmp/many_out.txt"
check "batched query under the cap" test "$(wc -l <"$tmp/many_out.txt")" -eq 1001
expect "download result before Remesh" FAILED_PRECONDITION "Remesh first" "$bin" download "$e" -o "$tmp/r.drc" --result "${a[@]}"

"$bin" session close "$s" "${a[@]}" >/dev/null
check "close exit 0" test $? -eq 0
expect "closed session" NOT_FOUND "not found" "$bin" session get "$s" "${a[@]}"
check "server survived every error" kill -0 "$server_pid"

# -- drain: NOT_SERVING during the delay, exit 0 -----------------------------------------------
start_server --drain-delay 3
kill -TERM "$server_pid"
sleep 0.5
"$bin" health --server "$addr" >"$tmp/h2.txt"
check "draining: NOT_SERVING" grep -qx NOT_SERVING "$tmp/h2.txt"
wait "$server_pid"
check "drained server exits 0" test $? -eq 0
finish
