#!/usr/bin/env bash
# Oike et al.'s Fig. 12 (zoom and focus following a receding ball) through the real VISCA driver
# against two simulated VISCA cameras (configs/hw/oike2007_visca_sim.yaml) on the wall clock,
# repeated, next to the same config on the world's clock (lockstep: the same every time). A
# wall-clock run depends on the machine's load, so runs differ. Per run, from summary.json:
# how many of the 90 cycles both trackers tracked, the reads that reused a frame, the right
# (zooming) camera's mean frame age and its ball's image size and blur at the end (Fig. 12's
# measures, from the world's truth). Run by hand, not in ctest:
#
#   bench/oike_visca_wall.sh [BUILD_DIR] [RUNS]        defaults: build 5
set -euo pipefail

build=${1:-build}
runs=${2:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
saccade="$build/apps/saccade"
[[ -x "$saccade" ]] || { echo "oike_visca_wall: no saccade binary under $build" >&2; exit 1; }
command -v python3 >/dev/null || { echo "oike_visca_wall: python3 needed to read summary.json" >&2; exit 1; }
config="$root/configs/hw/oike2007_visca_sim.yaml"
out=$(mktemp -d /tmp/saccade_oike_visca_wall.XXXXXX)

row() {  # row LABEL DIR
  python3 - "$1" "$2/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[2]))
age = s["camera_set"].get("frame_age_s", {}).get("right", {}).get("mean", float("nan"))
print(f'{sys.argv[1]:>8} {s["cycles_both_tracking"]:9d} {s["cycles"]:7d} {s["camera_set"]["reads_with_stale_frames"]:6d} '
      f'{1e3 * age:9.1f} {s["size_px"]["right"]["last"]:9.2f} {s["blur_px"]["right"]["last"]:9.3f} {s["stop_reason"]}')
PY
}

echo "oike_visca_wall: $runs wall-clock runs of $(basename "$config") ($(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg))"
printf '%8s %9s %7s %6s %9s %9s %9s %s\n' run tracking cycles stale age_r_ms size_r_px blur_r_px stop
"$saccade" run "$config" --clock lockstep --out "$out/lockstep" >"$out/lockstep.stdout" 2>&1 || true
row lockstep "$out/lockstep"
tracked=0
for k in $(seq 1 "$runs"); do
  dir="$out/run$k"
  "$saccade" run "$config" --out "$dir" >"$dir.stdout" 2>&1 || true
  if [[ ! -f "$dir/summary.json" ]]; then
    echo "oike_visca_wall: run $k wrote no summary.json (see $dir.stdout)" >&2
    continue
  fi
  row "$k" "$dir"
  if python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(0 if s["cycles_both_tracking"] == s["cycles"] and s["stop_reason"] == "completed" else 1)' "$dir/summary.json"; then
    tracked=$((tracked + 1))
  fi
done
echo "oike_visca_wall: $tracked of $runs wall-clock runs tracked the ball in both cameras at every cycle (outputs in $out)"
