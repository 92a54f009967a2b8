#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the pipeline stages
# that exist today on a bundled sample (fandisk), printing their summary.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/setup.sh
ACSMESH_BUILD_TESTS=OFF bash scripts/build.sh "$root/build" >/dev/null
sample=${1:-"$root/tests/data/fandisk.off"}
mkdir -p "$root/out"
echo "== acsmesh info $sample =="
"$root/build/bin/acsmesh" info "$sample"
