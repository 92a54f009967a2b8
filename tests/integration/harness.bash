# Shared by the integration scripts: `source` it with the script's arguments
# (ACSMESH_BINARY TEST_DATA_DIR). Sets bin, data, py and a temporary folder tmp, and provides
# check NAME CONDITION... and finish (prints the closing count line, fails on any failure).
set -u
bin=$1
data=$2
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
check() {  # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else echo "FAIL: $name"; failed=$((failed + 1)); fi
}
finish() {
  echo "$passed passed, $failed failed"
  test "$failed" -eq 0
}
