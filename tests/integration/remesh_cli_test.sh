#!/usr/bin/env bash
# `acsmesh remesh` in-process on the issue's meshes at default parameters, asserting the aims as
# properties of the quality report (tests never assert times): metric lengths, Hausdorff,
# features, validity, manifoldness; isotropic runs for the angle and α aims; determinism across
# thread counts; every output format; bad parameters. Also `render` and `generate cube|cylinder`.
# Usage: remesh_cli_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
shared=$(cd "$data/../../.." && pwd)/shared/data/meshes

# aims NAME REPORT CLOSED(1|0) ISOTROPIC(1|0) [KNOWN_GAP...]: the issue's aims on one report.
# A known gap (hausdorff, inverted, alpha) is printed, not failed: each is listed in
# docs/remeshing.md under "Known gaps" and stays open in the issue until it is fixed.
aims() {
  local report=$2 closed=$3 iso=$4
  shift 4
  "$py" - "$report" "$closed" "$iso" "$@" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); closed = sys.argv[2] == "1"; iso = sys.argv[3] == "1"
known = set(sys.argv[4:])
bad = []
if j["metric_length"]["share_in_range"] < 0.9: bad.append(f"share in range {j['metric_length']['share_in_range']}")
gaps = []
(gaps if "hausdorff" in known else bad).extend(
    [f"hausdorff {j['hausdorff']['max']:.4g}"] if j["hausdorff"]["max"] > 0.002 else [])
(gaps if "inverted" in known else bad).extend(
    [f"{j['inverted_triangles']} inverted"] if j["inverted_triangles"] else [])
if j["degenerate_triangles"]: bad.append("degenerate triangles")
if closed and not j["closed_manifold"]: bad.append("not a closed manifold")
if not closed and j["boundary_edges"] == 0: bad.append("boundary lost")
f = j["features"]
if f["corners_kept"] != f["corners_input"]: bad.append(f"corners {f['corners_kept']}/{f['corners_input']}")
if iso and j["angles"]["share_below_30"] > 0.02: bad.append(f"angles<30 {j['angles']['share_below_30']}")
if iso and j["alpha"]["min"] < 0.2:
    (gaps if "alpha" in known else bad).append(f"alpha min {j['alpha']['min']:.4g}")
if gaps: print("known gap: " + "; ".join(gaps), file=sys.stderr)
print("; ".join(bad) if bad else "ok")
sys.exit(1 if bad else 0)
PY
}

remesh_and_check() {  # NAME INPUT CLOSED ISOTROPIC KNOWN_GAPS [options]
  local name=$1 input=$2 closed=$3 iso=$4 known=$5
  shift 5
  "$bin" remesh "$input" -o "$tmp/$name.obj" --quiet --report "$tmp/$name.json" "$@" >/dev/null
  check "$name: remesh exit 0" test $? -eq 0
  # shellcheck disable=SC2086  # known is a word list
  check "$name: aims" aims "$name" "$tmp/$name.json" "$closed" "$iso" $known
}

remesh_and_check fandisk "$data/fandisk.off" 1 0 ""
remesh_and_check fandisk_iso "$data/fandisk.off" 1 1 "" --max-anisotropy 1
"$bin" generate t1 -o "$tmp/t1.obj" >/dev/null
remesh_and_check t1 "$tmp/t1.obj" 1 0 ""
remesh_and_check t1_iso "$tmp/t1.obj" 1 1 "" --max-anisotropy 1
remesh_and_check camelhead "$data/camelhead.off" 0 0 ""
remesh_and_check camelhead_iso "$data/camelhead.off" 0 1 "" --max-anisotropy 1
# A CAD plate with holes: with one smoothing step in the passes after the first, a needle
# (α 0.001) stayed between the corners of two hole rims (docs/remeshing.md, step 4).
remesh_and_check plate "$data/plate_holes.STL" 1 0 ""
check "plate_holes: α min >= 0.2 at the defaults" "$py" -c "
import json, sys; sys.exit(json.load(open('$tmp/plate.json'))['alpha']['min'] < 0.2)"
if [ -f "$shared/bunny.off" ]; then
  remesh_and_check bunny "$shared/bunny.off" 1 0 ""
  remesh_and_check bunny_iso "$shared/bunny.off" 1 1 "" --max-anisotropy 1
else
  echo "SKIP: bunny.off needs ../shared/data/meshes beside the project"
fi

# Hausdorff mode: the tolerance drives the sizes (decision 0004): the measured distance stays
# within it, and fandisk needs fewer triangles than at the paper's γc.
remesh_and_check fandisk_h "$data/fandisk.off" 1 0 "" --hausdorff 1e-3
check "fandisk --hausdorff 1e-3: Hausdorff <= 1e-3 D and fewer triangles than by default" \
  "$py" -c "
import json, sys
h, d = (json.load(open('$tmp/%s.json' % k)) for k in ('fandisk_h', 'fandisk'))
sys.exit(0 if h['hausdorff']['max'] <= 1e-3 and h['triangles'] < d['triangles'] else 1)"
check "fandisk --hausdorff 1e-3: the report states the request and that it was kept" "$py" -c "
import json, sys
h = json.load(open('$tmp/fandisk_h.json'))['hausdorff']
sys.exit(0 if h['requested'] == 1e-3 and h['within_requested'] is True else 1)"
"$bin" remesh "$data/fandisk.off" -o "$tmp/fandisk_h_again.obj" --quiet --hausdorff 1e-3 \
  >/dev/null 2>"$tmp/fandisk_h_stderr.txt"
check "fandisk --hausdorff 1e-3: no tolerance warning when it was kept" \
  test "$(grep -c 'beyond the requested' "$tmp/fandisk_h_stderr.txt")" = 0
check "the default report has no requested tolerance" "$py" -c "
import json, sys
h = json.load(open('$tmp/fandisk.json'))['hausdorff']
sys.exit(0 if h['requested'] is None and h['within_requested'] is None else 1)"
remesh_and_check fandisk_h_gc "$data/fandisk.off" 1 0 "" --hausdorff 1e-3 --curvature-ratio 0.15
check "fandisk --hausdorff with an explicit γc keeps it (more triangles than its default γc 1)" "$py" -c "
import json, sys
a, b = (json.load(open('$tmp/%s.json' % k))['triangles'] for k in ('fandisk_h_gc', 'fandisk_h'))
sys.exit(0 if a > b else 1)"

# The cube from a coarse and a fine polygonal input: similar counts, all 8 corners, 12 edges.
"$bin" generate cube --cells 21 -o "$tmp/cube_coarse_input.obj" >/dev/null
"$bin" generate cube --cells 54 -o "$tmp/cube_fine_input.obj" >/dev/null
remesh_and_check cube_coarse "$tmp/cube_coarse_input.obj" 1 1 ""
remesh_and_check cube_fine "$tmp/cube_fine_input.obj" 1 1 ""
check "cube: coarse and fine counts within 20 %" "$py" -c "
import json, sys
a, b = (json.load(open('$tmp/cube_%s.json' % k))['triangles'] for k in ('coarse', 'fine'))
sys.exit(0 if abs(a - b) <= 0.2 * max(a, b) else 1)"
check "cube: 8 corners" test "$("$py" -c "import json; print(json.load(open('$tmp/cube_fine.json'))['features']['corners_kept'])")" = 8
# At the paper's size (h_max = 0.2·D, docs/examples.md) the counts depend on how the sides'
# curves are cut: 136 against 108 before feature curves were thinned.
remesh_and_check cube_coarse_02 "$tmp/cube_coarse_input.obj" 1 1 "" --h-max 0.2
remesh_and_check cube_fine_02 "$tmp/cube_fine_input.obj" 1 1 "" --h-max 0.2
check "cube at h_max 0.2: coarse and fine counts within 20 %" "$py" -c "
import json, sys
a, b = (json.load(open('$tmp/cube_%s_02.json' % k))['triangles'] for k in ('coarse', 'fine'))
sys.exit(0 if abs(a - b) <= 0.2 * max(a, b) else 1)"

# Determinism: the same output for 1 and 2 threads.
"$bin" remesh "$data/fandisk.off" -o "$tmp/t1thread.obj" --quiet --no-quality --threads 1 >/dev/null
"$bin" remesh "$data/fandisk.off" -o "$tmp/t2thread.obj" --quiet --no-quality --threads 2 >/dev/null
check "same output for 1 and 2 threads" cmp -s "$tmp/t1thread.obj" "$tmp/t2thread.obj"

# Every writer: the format follows the extension, and the result reads back with its counts.
faces=$("$py" -c "import json; print(json.load(open('$tmp/fandisk.json'))['triangles'])")
for ext in off ply stl drc; do
  "$bin" remesh "$data/fandisk.off" -o "$tmp/out.$ext" --quiet --no-quality >/dev/null
  check "writes .$ext" test $? -eq 0
  check ".$ext reads back with $faces faces" grep -qE "^faces +$faces " <("$bin" info "$tmp/out.$ext")
done

# Bad parameters: CLI bounds (exit 2) and engine checks (exit 1), each naming the option.
"$bin" remesh "$data/fandisk.off" -o "$tmp/x.obj" --gradation 1 2>"$tmp/e.txt" >/dev/null
check "gradation 1 refused (exit 2)" test $? -eq 2
"$bin" remesh "$data/fandisk.off" -o "$tmp/x.obj" --reuse 9 2>"$tmp/e.txt" >/dev/null
check "bad reuse refused (exit 1)" test $? -eq 1
check "bad reuse names --reuse" grep -q -- "--reuse" "$tmp/e.txt"
"$bin" remesh "$data/fandisk.off" -o "$tmp/x.obj" --h-min 0.6 --h-max 0.5 2>"$tmp/e.txt" >/dev/null
check "h_min above h_max refused (exit 1)" test $? -eq 1
check "names h_max" grep -q "h_max" "$tmp/e.txt"
"$bin" remesh "$data/bad/does-not-exist.off" -o "$tmp/x.obj" 2>/dev/null
check "missing input refused (exit 2)" test $? -eq 2

# Pictures and the §7 generators.
"$bin" render "$tmp/fandisk.obj" -o "$tmp/f.png" --width 64 --height 48 >/dev/null
check "render writes a PNG" test "$(head -c 4 "$tmp/f.png" | tail -c 3)" = PNG
"$bin" generate cylinder -o "$tmp/cyl.obj" >/dev/null
check "generate cylinder" grep -qE "^faces +[0-9]+" <("$bin" info "$tmp/cyl.obj")
finish
