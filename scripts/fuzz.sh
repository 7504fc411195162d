#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/, -DSACCADE_FUZZ=ON, clang-14 with
# -fsanitize=fuzzer,address,undefined) in build-fuzz/ and runs each for SECONDS (default 20,
# CI's budget) on its seed corpus tests/fuzz/corpus/<target>/ (docs/fuzzing.md).
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET ...]
#
# Per target it prints one line "fuzz <target>: <executions> executions in <s> s, <result>";
# new corpus entries go to build-fuzz/corpus/<target>/ (the shipped seeds are not modified), a
# crashing, leaking or hanging input to build-fuzz/artifacts/<target>/. Exit status 1 if any
# target found something. FUZZ_JOBS=N runs N targets at once (default 1); FUZZ_NICE=N runs
# them under nice -n N (default 10). FUZZ_SEED=N fixes libFuzzer's mutation seed (default: a
# new one each run); the test command's fuzz stage uses FUZZ_SEED=1, so what it runs is the
# same sequence on every CI run and a landing does not depend on a lucky mutation.
set -euo pipefail
# Exit codes: 0 no finding, 1 a finding, 3 the fuzz build could not be configured or built.
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
seconds=${1:-20}
shift || true

for tool in clang-14 clang++-14; do
  command -v "$tool" > /dev/null || { echo "saccade fuzz: $tool is missing (Debian packages clang-14 libfuzzer-14-dev)" >&2; exit 1; }
done
export CCACHE_BASEDIR="$repo" CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-30G}
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" \
    -DSACCADE_FUZZ=ON -DSACCADE_BUILD_TESTS=OFF -DSACCADE_BUILD_BENCH=OFF > build-fuzz.configure.log 2>&1 \
    || { cat build-fuzz.configure.log; exit 3; }
fi
cmake --build build-fuzz -j "$(nproc)" --target saccade_fuzzers > build-fuzz.build.log 2>&1 \
  || { echo "saccade fuzz: build FAILED (build-fuzz.build.log):"; tail -30 build-fuzz.build.log; exit 3; }

if [ $# -gt 0 ]; then
  targets=("$@")
else
  mapfile -t targets < <(sed -n 's/^saccade_fuzzer(\(fuzz_[a-z_]*\) .*/\1/p' tests/fuzz/CMakeLists.txt)
fi

# One target: its own scratch folder, corpus and artifacts; the summary line from libFuzzer's
# final stats.
run_one() {
  local target=$1 name=${1#fuzz_}
  local corpus=build-fuzz/corpus/$name artifacts=build-fuzz/artifacts/$name log=build-fuzz/fuzz-$name.log
  mkdir -p "$corpus" "$artifacts"
  local scratch
  scratch=$(mktemp -d)
  local status=0
  # Leaks are findings (libFuzzer checks each input's allocations); -timeout: one input taking
  # longer than 30 s is a hang; -rss_limit_mb: memory growth past 2 GB is a finding.
  TMPDIR=$scratch ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    nice -n "${FUZZ_NICE:-10}" "build-fuzz/tests/fuzz/$target" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 \
    -print_final_stats=1 ${FUZZ_SEED:+-seed="$FUZZ_SEED"} -artifact_prefix="$artifacts/" "$corpus" "tests/fuzz/corpus/$name" > "$log" 2>&1 || status=$?
  rm -rf "$scratch"
  local execs
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ "$status" -eq 0 ]; then
    echo "fuzz $target: ${execs:-?} executions in $seconds s, no finding"
  else
    echo "fuzz $target: FINDING after ${execs:-?} executions (exit $status): $(ls "$artifacts" | head -3 | tr '\n' ' ')see $log"
  fi
  return "$status"
}

failed=0
jobs=${FUZZ_JOBS:-1}
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if [ "${#pids[@]}" -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || failed=1; done
exit "$failed"
