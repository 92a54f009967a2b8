#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the pipeline stages
# that exist today on a bundled sample (fandisk): reading and preprocessing, metric sources and
# the adaptive control space, printing their summary and writing the control space to out/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/setup.sh
bash scripts/build.sh "$root/build" >/dev/null
sample=${1:-"$root/tests/data/fandisk.off"}
mkdir -p "$root/out"
echo "== acsmesh info $sample =="
"$root/build/bin/acsmesh" info "$sample"
echo
echo "== acsmesh control-space $sample =="
"$root/build/bin/acsmesh" control-space "$sample" --save "$root/out/sample.acs" \
  --vtk "$root/out/sample.vtu"
