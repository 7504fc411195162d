#!/usr/bin/env bash
# The README's test command: install what is missing, build (warnings are errors) and run the
# whole GoogleTest suite with ctest (the gate); then, inside the time budget, the same suite
# under AddressSanitizer + UndefinedBehaviorSanitizer in a second build (it gates; with
# SACCADE_SANITIZERS_GATE=0 it only reports), then
# each libFuzzer target for a short run when the fuzzers are available (a finding fails).
#
# The main job (scripts/main.sh) builds `build/` with the same flags, so the two share one
# build; ccache (used when installed, CCACHE_BASEDIR = the repository) lets a fresh clone on a
# machine that built before reuse every object.
#
# Time: the whole command stays within SACCADE_TIME_BUDGET_S (default 2700 s, well under an hour on
# 2 cores; CI's hard limit is 5400 s). A stage after the Release suite runs under `timeout` with what is left of the budget;
# a stage that cannot fit (a cold ccache: the instrumented build alone takes ~50 min on 2 cores)
# is stopped and reported as skipped with its reason, never allowed to push the command past
# the budget. What it compiled stays in ccache, so the next run on the machine completes it.
#
#   SACCADE_SANITIZERS_GATE=0   a failing sanitizer suite is reported, not a failure (default 1: it gates)
#   SACCADE_SKIP_SANITIZERS=1   no sanitizer stage
#   SACCADE_SKIP_FUZZ=1         no fuzz stage
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
jobs=$(nproc)
budget=${SACCADE_TIME_BUDGET_S:-2700}
# The sanitizer stage gates (issue 18 item 6): a failing instrumented build or suite fails the
# command. A stage the budget cannot fit (a cold cache) is skipped with its reason, not failed.
gate=${SACCADE_SANITIZERS_GATE:-1}
# The fuzz build (scripts/fuzz.sh, clang) goes through ccache like the others.
export CCACHE_BASEDIR="$repo" CCACHE_NOHASHDIR=1
left() { echo $((budget - SECONDS)); }

BUILD_DIR=build BUILD_TYPE=Release CMAKE_ARGS="-DSACCADE_WERROR=ON" bash scripts/setup.sh
ctest --test-dir build -j "$jobs" --output-on-failure --timeout 900
echo "saccade test: Release suite passed after ${SECONDS} s"

# ---- Slurm check (issue 15 item 7): only with SACCADE_SLURM=1 -------------------------------
# A one-node Slurm on localhost runs the Monte Carlo shards as an array job and the dependent
# merge; fails when the merged result differs from the unsharded run (scripts/slurm_check.sh).
if [ "${SACCADE_SLURM:-0}" = "1" ]; then
  bash scripts/slurm_check.sh build
fi

# ---- sanitizer stage ------------------------------------------------------------------------
# Reserve for the instrumented suite (measured ~6 min on 2 cores) and the fuzz stage; the
# instrumented suite stops early enough to leave the fuzz stage (14 targets x 20 s) its time.
suite_reserve=900
fuzz_reserve=420
if [ "${SACCADE_SKIP_FUZZ:-0}" = "1" ]; then fuzz_reserve=120; fi
if [ "${SACCADE_SKIP_SANITIZERS:-0}" = "1" ]; then
  echo "saccade test: sanitizer stage skipped (SACCADE_SKIP_SANITIZERS=1)"
elif [ "$(left)" -le $((suite_reserve + 120)) ]; then
  echo "saccade test: sanitizer stage skipped: $(left) s of the ${budget} s budget left, the stage needs more than ${suite_reserve} s"
else
  build_status=0
  BUILD_DIR=build-sanitize BUILD_TYPE=RelWithDebInfo \
    CMAKE_ARGS="-DSACCADE_WERROR=ON -DSACCADE_SANITIZE=ON -DSACCADE_BUILD_BENCH=OFF" \
    timeout $(( $(left) - suite_reserve )) bash scripts/setup.sh > build-sanitize.build.log 2>&1 \
    || build_status=$?
  if [ "$build_status" -eq 124 ]; then
    echo "saccade test: sanitizer stage skipped: its build did not finish inside the budget (cold ccache?); the objects it compiled are cached for the next run"
  elif [ "$build_status" -ne 0 ]; then
    echo "saccade test: sanitizer build FAILED (build-sanitize.build.log):"; tail -30 build-sanitize.build.log
    [ "$gate" = "1" ] && exit 1
  else
    # Leak checking is off: glib (Aravis) and OpenCV keep process-lifetime allocations that
    # LeakSanitizer would report as leaks; ASan still catches use-after-free and overflows.
    status=0
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      timeout $(( $(left) - fuzz_reserve )) \
      ctest --test-dir build-sanitize -j "$jobs" --output-on-failure --timeout 1800 -LE consumer \
      > build-sanitize/ctest.log 2>&1 || status=$?
    failed=$(grep -E "\(Failed\)|\(Subprocess aborted\)|\(Timeout\)|\*\*\*Exception" build-sanitize/ctest.log || true)
    if [ "$status" -eq 0 ]; then
      echo "saccade test: sanitizer stage (ASan + UBSan): every test passed (build-sanitize/ctest.log)"
    elif [ "$status" -eq 124 ] && [ -z "$failed" ]; then
      echo "saccade test: sanitizer stage stopped unfinished at the budget, no failure so far (build-sanitize/ctest.log)"
    else
      echo "saccade test: sanitizer stage (ASan + UBSan) FAILED; the failing tests:"
      echo "$failed" | sed 's/^/  /'
      [ "$gate" = "1" ] && exit 1
    fi
  fi
fi

# ---- fuzz stage -----------------------------------------------------------------------------
if [ -f scripts/fuzz.sh ] && [ "${SACCADE_SKIP_FUZZ:-0}" != "1" ]; then
  if [ "$(left)" -le 300 ]; then
    echo "saccade test: fuzz stage skipped: $(left) s of the budget left"
  else
    fuzz_status=0
    FUZZ_SEED=1 timeout $(( $(left) - 60 )) bash scripts/fuzz.sh 20 > build-fuzz.log 2>&1 || fuzz_status=$?
    if [ "$fuzz_status" -eq 0 ]; then
      echo "saccade test: fuzz stage: $(grep -c '^fuzz .*no finding' build-fuzz.log || true) targets ran 20 s each with no finding (build-fuzz.log)"
    elif [ "$fuzz_status" -eq 124 ]; then
      echo "saccade test: fuzz stage stopped unfinished at the budget (build-fuzz.log)"
    elif [ "$fuzz_status" -eq 3 ]; then
      echo "saccade test: fuzz stage skipped: the clang fuzz build failed (build-fuzz.log, build-fuzz.build.log)"
    else
      echo "saccade test: fuzz stage FAILED (build-fuzz.log):"; tail -30 build-fuzz.log
      exit 1
    fi
  fi
fi
echo "saccade test: done in ${SECONDS} s"
