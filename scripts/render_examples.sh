#!/usr/bin/env bash
# Rebuilds the paper's examples (§6, §7) and the docs' pictures: generates the inputs, remeshes
# them with the CLI, renders inputs and results to docs/pictures/*.png and writes the counts to
# docs/pictures/examples.tsv. Usage: scripts/render_examples.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
acsmesh="$build/bin/acsmesh"
[ -x "$acsmesh" ] || bash "$root/scripts/build.sh" "$build"
out="$root/docs/pictures"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
table="$out/examples.tsv"
printf 'example\tinput_vertices\tinput_faces\toutput_vertices\toutput_triangles\tparameters\n' >"$table"

# remesh NAME INPUT [remesh options...]: remeshes, renders input and result, adds a table row.
remesh() {
  local name=$1 input=$2
  shift 2
  "$acsmesh" remesh "$input" -o "$work/$name.result.obj" --quiet --report "$work/$name.json" "$@" \
    | tee "$work/$name.log"
  "$acsmesh" render "$input" -o "$out/${name}_input.png" $view >/dev/null
  "$acsmesh" render "$work/$name.result.obj" -o "$out/${name}_result.png" $view >/dev/null
  # "remeshed IN: NV vertices, NF faces -> NP vertices, NT triangles -> OUT"
  sed -E 's/.*: ([0-9]+) vertices, ([0-9]+) faces -> ([0-9]+) vertices, ([0-9]+) triangles.*/\1\t\2\t\3\t\4/' \
    "$work/$name.log" | head -1 | sed "s/^/$name\t/;s/\$/\t$*/" >>"$table"
}

view="--width 480 --height 360"
"$acsmesh" generate t1 -o "$work/t1.obj" >/dev/null
remesh t1_gc015 "$work/t1.obj" --curvature-ratio 0.15
remesh t1_gc03 "$work/t1.obj" --curvature-ratio 0.3
"$acsmesh" generate cube --cells 21 -o "$work/cube_coarse.obj" >/dev/null
"$acsmesh" generate cube --cells 54 -o "$work/cube_fine.obj" >/dev/null
remesh cube_coarse "$work/cube_coarse.obj" --h-max 0.2
remesh cube_fine "$work/cube_fine.obj" --h-max 0.2
remesh cube_coarse_default "$work/cube_coarse.obj"
remesh cube_fine_default "$work/cube_fine.obj"

"$acsmesh" generate cylinder -o "$work/cylinder.obj" >/dev/null
remesh cylinder "$work/cylinder.obj" --max-anisotropy 8
view="--width 480 --height 360 --azimuth 200"
remesh fandisk "$root/tests/data/fandisk.off"
view="--width 480 --height 360 --azimuth 100 --elevation 10"
remesh camelhead "$root/tests/data/camelhead.off"
column -t -s $'\t' "$table"
