#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan, build-fuzz/), replays the committed
# crash reproducers (fuzz/regressions/<target>/), then runs each target for FUZZ_SECONDS over its
# seed corpus (fuzz/make_corpus.sh) and a working corpus kept in build-fuzz/fuzz-corpus/.
# Exits non-zero on any finding (crash, UB, leak, timeout, out-of-memory); the input that
# triggered it is left in build-fuzz/fuzz-artifacts/<target>/. Prints executions per target.
# Environment: FUZZ_SECONDS (default 60 per target), FUZZ_TARGETS (default: all, space-separated
# names such as "obj_reader_fuzzer draco_decode_fuzzer"), ACSMESH_JOBS (build parallelism).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
seconds=${FUZZ_SECONDS:-60}
all="draco_decode_fuzzer obj_reader_fuzzer off_reader_fuzzer ply_reader_fuzzer stl_reader_fuzzer
     control_space_loader_fuzzer service_requests_fuzzer"
targets=${FUZZ_TARGETS:-$all}

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
echo "== fuzz build (clang-14, ASan + UBSan + libFuzzer) in $build =="
start=$(date +%s)
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DACSMESH_BUILD_FUZZERS=ON -DACSMESH_BUILD_SERVER=ON -DACSMESH_BUILD_TESTS=OFF \
  -DACSMESH_BUILD_CLIENT=OFF "${launcher[@]}" >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" -j"${ACSMESH_JOBS:-$(nproc)}" --target $targets acsmesh_fuzz_seeds
echo "build: $(( $(date +%s) - start )) s"

seeds="$build/fuzz-seeds"
bash "$root/fuzz/make_corpus.sh" "$seeds" "$build/bin/acsmesh_fuzz_seeds"

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=()
summary=()
for t in $targets; do
  bin="$build/bin/$t"
  regressions="$root/fuzz/regressions/$t"
  if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
    echo "== $t: replaying $(ls "$regressions" | wc -l) reproducers =="
    if ! "$bin" -timeout=10 "$regressions"/* >"$build/$t.replay.log" 2>&1; then
      tail -40 "$build/$t.replay.log"
      failed+=("$t (reproducer)")
      continue
    fi
  fi
  corpus="$build/fuzz-corpus/$t"
  artifacts="$build/fuzz-artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  echo "== $t: ${seconds} s =="
  log="$build/$t.log"
  rc=0
  # -timeout: one input longer than 10 s is a hang; -malloc_limit_mb turns a single huge
  # allocation into a finding instead of a silent std::bad_alloc.
  "$bin" "$corpus" "$seeds/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1 || rc=$?
  execs=$(grep -m1 '^stat::number_of_executed_units' "$log" | awk '{print $2}')
  rate=$(grep -m1 '^stat::average_exec_per_sec' "$log" | awk '{print $2}')
  cov=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -o 'cov: [0-9]*' || true)
  summary+=("$(printf '%-30s %10s execs %8s exec/s  %s  rc=%s' "$t" "${execs:-?}" "${rate:-?}" "$cov" "$rc")")
  if [ "$rc" != 0 ]; then
    grep -E 'ERROR|runtime error|SUMMARY|Test unit written|deadly|timeout|out-of-memory' "$log" | head -20
    failed+=("$t")
  fi
done
echo "== fuzz summary (${seconds} s per target) =="
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "FUZZ FINDINGS in: ${failed[*]} (inputs in $build/fuzz-artifacts/, logs $build/*.log)"
  exit 1
fi
