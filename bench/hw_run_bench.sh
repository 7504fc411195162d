#!/usr/bin/env bash
# Timing of both papers' `saccade run` configs against simulated devices, next to cyclictest
# (Debian rt-tests) at the same period on the same machine. Run by hand, not in ctest:
#
#   bench/hw_run_bench.sh [BUILD_DIR] [SECONDS]        defaults: build, 10
#
# For each config it runs `saccade run CONFIG --duration SECONDS --out DIR`, then
# `cyclictest -m -i <period_us> -l <cycles the run executed> -q -h 100000`, and prints one
# table row: the loop's period-error, wake-latency and execution-time percentiles and its
# overruns (loop_stats.json, hw/loop_stats.hpp), and cyclictest's wake-latency p99 (its
# histogram, 1 us buckets, nearest rank as LoopStats) and max. All figures in microseconds.
# Both run under SCHED_OTHER unless the config asks for SCHED_FIFO (the _sim configs do not).
set -euo pipefail

build=${1:-build}
seconds=${2:-10}
root=$(cd "$(dirname "$0")/.." && pwd)
saccade="$build/apps/saccade"
[[ -x "$saccade" ]] || saccade="$build/saccade"
[[ -x "$saccade" ]] || { echo "hw_run_bench: no saccade binary under $build (cmake --build $build --target saccade)" >&2; exit 1; }
command -v cyclictest >/dev/null || { echo "hw_run_bench: cyclictest not found (apt-get install rt-tests)" >&2; exit 1; }
command -v python3 >/dev/null || { echo "hw_run_bench: python3 needed to read loop_stats.json" >&2; exit 1; }
out=$(mktemp -d /tmp/saccade_hw_run_bench.XXXXXX)

# p99 and max (us) of cyclictest's histogram on stdin.
cyclictest_p99() {
  python3 -c '
import sys
counts, overflow, mx = {}, 0, 0
for line in sys.stdin:
    if line.startswith("# Max Latencies:"):
        mx = max(int(v) for v in line.split(":")[1].split())
    elif line.startswith("# Histogram Overflows:"):
        overflow = sum(int(v) for v in line.split(":")[1].split())
    elif not line.startswith("#"):
        f = line.split()
        if len(f) >= 2:
            counts[int(f[0])] = counts.get(int(f[0]), 0) + sum(int(v) for v in f[1:])
total = sum(counts.values()) + overflow
rank, seen, p99 = (99 * total + 99) // 100, 0, mx
for b in sorted(counts):
    seen += counts[b]
    if seen >= rank:
        p99 = b
        break
print(p99, mx)'
}

printf '%-18s %7s %7s | %9s %9s %9s %9s | %9s %9s | %9s %9s | %8s %7s | %9s %9s\n' \
  config period cycles "perr p50" "perr p99" "perr p99.9" "perr max" "wake p50" "wake p99" "exec p50" "exec p99" \
  overruns skipped "ct p99" "ct max"
for config in zhao2011_sim oike2007_sim; do
  dir="$out/$config"
  "$saccade" run "$root/configs/hw/$config.yaml" --duration "$seconds" --out "$dir" >"$dir.stdout" 2>&1 ||
    echo "hw_run_bench: $config did not complete (see $dir.stdout); its statistics are still printed" >&2
  [[ -f "$dir/loop_stats.json" ]] || { echo "hw_run_bench: $config wrote no loop_stats.json (see $dir.stdout)" >&2; continue; }
  read -r period_us cycles row < <(python3 - "$dir/loop_stats.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
us = lambda h, k: f"{1e6 * s[h][k]:9.1f}"
print(round(1e6 * s["nominal_period_s"]), s["cycles"],
      "| " + " ".join([us("period_error_s", "p50"), us("period_error_s", "p99"), us("period_error_s", "p99.9"), us("period_error_s", "max"),
                "|", us("wake_latency_s", "p50"), us("wake_latency_s", "p99"), "|", us("execution_time_s", "p50"),
                us("execution_time_s", "p99"), "|", f"{s['overruns']:8d}", f"{s['skipped_periods']:7d}"]))
EOF
  )
  read -r ct_p99 ct_max < <(cyclictest -m -i "$period_us" -l "$cycles" -q -h 100000 2>/dev/null | cyclictest_p99)
  printf '%-18s %7s %7s %s | %9s %9s\n' "$config" "$period_us" "$cycles" "$row" "$ct_p99" "$ct_max"
done
echo "(us; perr = period error, wake = wake latency, exec = execution time, ct = cyclictest wake latency; results in $out)"
