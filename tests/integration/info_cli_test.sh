#!/usr/bin/env bash
# Runs the real `acsmesh info` binary on real files and crafted bad files.
# Usage: info_cli_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
json_field() {  # json_field FILE PYTHON_EXPR
  "$py" -c "import json,sys; d=json.load(open('$1')); print($2)"
}

# A polygonal CAD cylinder: 20-gon caps kept, 40 sharp rim edges, closed genus 0.
"$bin" info --json "$data/cylinder.obj" >"$tmp/cyl.json"
check "cylinder exit code" test $? -eq 0
check "cylinder 20-gons kept" test "$(json_field "$tmp/cyl.json" "d['faces_by_degree']['20']")" = 2
check "cylinder sharp rim" test "$(json_field "$tmp/cyl.json" "d['sharp_edges']")" = 40
check "cylinder genus" test "$(json_field "$tmp/cyl.json" "d['closed_component_genus']")" = "[0]"

# Binary STL whose header starts with "solid": welded to 618 vertices, genus 5.
"$bin" info --json "$data/plate_holes.STL" >"$tmp/plate.json"
check "plate vertices" test "$(json_field "$tmp/plate.json" "d['vertices']")" = 618
check "plate genus" test "$(json_field "$tmp/plate.json" "d['closed_component_genus']")" = "[5]"

# Text output names the file.
"$bin" info "$data/camelhead.off" >"$tmp/camel.txt"
check "text output" grep -q "camelhead.off" "$tmp/camel.txt"

# Bad input: clear error naming file and line, exit code 1, no crash.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n' >"$tmp/bad_index.obj"
"$bin" info "$tmp/bad_index.obj" 2>"$tmp/err.txt" >/dev/null
check "bad index exit 1" test $? -eq 1
check "bad index message" grep -q "bad_index.obj:line 4" "$tmp/err.txt"

printf 'v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$tmp/nan.obj"
"$bin" info "$tmp/nan.obj" 2>"$tmp/err.txt" >/dev/null
check "nan exit 1" test $? -eq 1
check "nan message" grep -q "line 1" "$tmp/err.txt"

head -c 1000 /dev/urandom >"$tmp/random.bin"
"$bin" info "$tmp/random.bin" 2>"$tmp/err.txt" >/dev/null
check "random bytes exit 1" test $? -eq 1

"$bin" info "$tmp/does-not-exist.obj" 2>/dev/null >/dev/null
check "missing file is an error" test $? -ne 0

finish
