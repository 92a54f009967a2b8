#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs every test, then runs
# the unit tests again in an AddressSanitizer + UBSan build, and (in CI, or with ACSMESH_FUZZ=1)
# every libFuzzer target for a bounded time (scripts/fuzz.sh). Exits non-zero if any test fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

bash scripts/setup.sh

echo "== build (RelWithDebInfo) =="
bash scripts/build.sh "$root/build" -DACSMESH_BUILD_SERVER=ON
echo "== tests =="
ctest --test-dir "$root/build" --output-on-failure -j2 --timeout 600

if [ "${ACSMESH_SKIP_SANITIZERS:-0}" != "1" ]; then
  echo "== unit tests under AddressSanitizer + UBSan =="
  # Optimised (-O2 -g): ASan and UBSan keep their checks, and the suite runs ~3x faster than -O0.
  ACSMESH_BUILD_TYPE=RelWithDebInfo bash scripts/build.sh "$root/build-asan" -DACSMESH_SANITIZE=ON \
    -DACSMESH_BUILD_CLIENT=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$root/build-asan" --output-on-failure -j2 -L unit --timeout 900
fi

# Fuzzing: on in CI (CI=true) or when asked (ACSMESH_FUZZ=1); ACSMESH_FUZZ=0 turns it off.
# FUZZ_SECONDS per target: docs/reliability.md explains the CI default.
if [ "${ACSMESH_FUZZ:-${CI:-false}}" = "1" ] || [ "${ACSMESH_FUZZ:-${CI:-false}}" = "true" ]; then
  echo "== fuzzing (scripts/fuzz.sh) =="
  FUZZ_SECONDS=${FUZZ_SECONDS:-30} bash scripts/fuzz.sh
fi
