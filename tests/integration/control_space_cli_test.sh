#!/usr/bin/env bash
# Runs the real `acsmesh control-space`, `generate t1` and `eval table1` commands.
# Usage: control_space_cli_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"

"$bin" control-space "$data/cylinder.obj" --save "$tmp/c.acs" --vtk "$tmp/c.vtu" >"$tmp/out.txt"
check "control-space exit 0" test $? -eq 0
check "control-space reports leaves" grep -q "leaves" "$tmp/out.txt"
check "contour sources on the rim" grep -qE "\+ [1-9][0-9]* contour" "$tmp/out.txt"
check "binary file written" test -s "$tmp/c.acs"
check "vtu is an unstructured grid" grep -q "UnstructuredGrid" "$tmp/c.vtu"

"$bin" control-space "$data/cylinder.obj" --reuse 7 2>"$tmp/err.txt" >/dev/null
check "bad reuse exit 1" test $? -eq 1
check "bad reuse names the option" grep -q -- "--reuse" "$tmp/err.txt"

"$bin" generate t1 -o "$tmp/t1.obj" --vertices 3000 >/dev/null
check "generate t1 exit 0" test $? -eq 0
"$bin" info --json "$tmp/t1.obj" >"$tmp/t1.json"
check "T1 is a closed torus after cleanup" test \
  "$("$py" -c "import json; print(json.load(open('$tmp/t1.json'))['closed_component_genus'])")" = "[1]"

# Table 1 aims (issue 4): INT-0 and AVE-0 agree with F at >= 99.8 % of the vertices (delta on
# T below 0.5); the reuse rows stay within 2x of the "0" rows' out-of-bucket count with at
# least 2x fewer fits.
"$bin" eval table1 --json >"$tmp/table1.json"
check "eval table1 exit 0" test $? -eq 0
"$py" - "$tmp/table1.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
rows = {(r["acs1"], r["acs2"]): r["delta_length_form"]["buckets"] for r in t["rows"]}
fits = {s["name"]: s["fits"] for s in t["source_sets"]}
def below(key):
    b = rows[key]
    return b[0] / sum(b)
def outside(key):
    return sum(rows[key][1:])
ok = below(("INT-F", "INT-0")) >= 0.998 and below(("AVE-F", "AVE-0")) >= 0.998
for method in ("INT", "AVE"):
    base = max(1, outside((method + "-F", method + "-0")))
    ok = ok and outside((method + "-F", method + "-01")) <= 2 * base
ok = ok and 2 * fits["01"] <= fits["0"]
print("table1 aims", "met" if ok else "NOT met", rows, fits)
sys.exit(0 if ok else 1)
PY
check "table1 aims" test $? -eq 0

finish
