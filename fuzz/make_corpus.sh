#!/usr/bin/env bash
# Seed corpora of the fuzz targets, from the real files in tests/data (nothing large committed):
# small files copied as they are (their own comments, normals, texture coordinates, binary STL),
# the crafted bad Draco files, and every format and Draco variant written by the project's own
# writers plus control spaces and service call sequences (acsmesh_fuzz_seeds).
# Usage: fuzz/make_corpus.sh OUT_DIR SEEDS_PROGRAM   (OUT_DIR/<target>/ per fuzz target)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: make_corpus.sh OUT_DIR SEEDS_PROGRAM}
seeds=${2:?usage: make_corpus.sh OUT_DIR SEEDS_PROGRAM}
data="$root/tests/data"
gen="$out/generated"
rm -rf "$out"
mkdir -p "$out"/{draco_decode,obj_reader,off_reader,ply_reader,stl_reader,control_space_loader,service_requests}_fuzzer

# Small meshes only (seeds set libFuzzer's default max_len; big seeds slow every execution).
"$seeds" "$gen" "$data/chamfer-cube.off" "$data/spot_control_mesh.obj" >/dev/null
cp "$gen"/draco/* "$out/draco_decode_fuzzer/"
cp "$gen"/obj/* "$out/obj_reader_fuzzer/"
cp "$gen"/off/* "$out/off_reader_fuzzer/"
cp "$gen"/ply/* "$out/ply_reader_fuzzer/"
cp "$gen"/stl/* "$out/stl_reader_fuzzer/"
cp "$gen"/control_space/* "$out/control_space_loader_fuzzer/"
cp "$gen"/service/* "$out/service_requests_fuzzer/"
rm -rf "$gen"

for f in chamfer-cube.off fandisk_quads.off; do cp "$data/$f" "$out/off_reader_fuzzer/"; done
for f in cylinder.obj spot_control_mesh.obj suzanne.obj; do cp "$data/$f" "$out/obj_reader_fuzzer/"; done
cp "$data/plate_holes.STL" "$out/stl_reader_fuzzer/"
cp "$data"/bad/draco/*.drc "$out/draco_decode_fuzzer/"
echo "seed corpora in $out: $(find "$out" -type f | wc -l) files"
