#!/usr/bin/env bash
# How long Oike et al.'s binocular tracker keeps the pendulum in both images when it runs in
# the fixed-rate loop against simulated devices (configs/hw/oike2007_sim.yaml: two sim: cameras,
# two devsim+ptu units through the real PTU driver). A wall-clock run depends on the machine's
# load, so runs differ; a lockstep run (CLOCK=lockstep: the loop on the simulated world's clock,
# docs/fixed-rate-loop.md) is the same every time. This repeats it and prints, per run, the
# run's own ground truth from summary.json
# (`ground_truth`: the world's target projected through the units' true angles): held_s (scene
# time until the target's centre first left either image), the fraction of cycles with it in
# both images and in the central third of both, the cycles that reused a frame, and the mean
# age of the frames the loop read (camera_set.frame_age_s; camera_set.align_s sets it). Run by
# hand, not in ctest:
#
#   bench/oike_sim_hold.sh [BUILD_DIR] [RUNS] [SECONDS] [RENDER] [CLOCK]
#                                            defaults: build 6 5 cheap wall
#
# RENDER=cheap runs the config on a copy of configs/oike2007/pendulum.yaml rendered in fast mode
# without motion blur and defocus (as the ctest smoke run does: two full renders per frame period do
# not keep up on a 2-core machine); RENDER=paper uses the paper config's render settings.
# Extra `key=value` URI settings for both units can be given in SACCADE_PTU_QUERY (default
# "accel=10", the shipped config's; "" runs the PTU at its factory acceleration).
# SACCADE_ALIGN_S replaces the shipped camera_set.align_s: a number [s], or "none" (the loop
# starts on no frame's phase, as before the key existed).
set -euo pipefail

build=${1:-build}
runs=${2:-6}
seconds=${3:-5}
render=${4:-cheap}
clock=${5:-wall}
query=${SACCADE_PTU_QUERY-accel=10}
align=${SACCADE_ALIGN_S:-shipped}
root=$(cd "$(dirname "$0")/.." && pwd)
saccade="$build/apps/saccade"
[[ -x "$saccade" ]] || saccade="$build/saccade"
[[ -x "$saccade" ]] || { echo "oike_sim_hold: no saccade binary under $build" >&2; exit 1; }
command -v python3 >/dev/null || { echo "oike_sim_hold: python3 needed to read summary.json" >&2; exit 1; }
out=$(mktemp -d /tmp/saccade_oike_sim_hold.XXXXXX)

world="$root/configs/oike2007/pendulum.yaml"
if [[ "$render" == cheap ]]; then
  python3 - "$world" "$out/pendulum.yaml" <<'PY'
import sys
text = open(sys.argv[1]).read()
import re
# The whole render: section (up to the next top-level key), whatever its quality line says.
section = re.compile(r"^render:\n(?:[ #].*\n|\n)*?(?=^\S)", re.M)
if not section.search(text):
    sys.exit("oike_sim_hold: pendulum.yaml has no render: section; update this script")
cheap = "render:\n  quality: fast\n  max_subsamples: 1\n  motion_blur: false\n  defocus: false\n\n"
open(sys.argv[2], "w").write(section.sub(cheap, text, count=1))
PY
  world="$out/pendulum.yaml"
elif [[ "$render" != paper ]]; then
  echo "oike_sim_hold: RENDER must be cheap or paper" >&2; exit 2
fi
[[ "$clock" == wall || "$clock" == lockstep ]] || { echo "oike_sim_hold: CLOCK must be wall or lockstep" >&2; exit 2; }
python3 - "$root/configs/hw/oike2007_sim.yaml" "$out/run.yaml" "$world" "$query" "$align" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
text = text.replace("../oike2007/pendulum.yaml", sys.argv[3])
text = re.sub(r'"devsim\+ptu:[^"]*"', '"devsim+ptu:' + ("?" + sys.argv[4] if sys.argv[4] else "") + '"', text)
text = text.replace("status_line: true", "status_line: false")
if sys.argv[5] != "shipped":
    line = re.compile(r"^  align_s: [^\n]*\n(?:^ {20,}#[^\n]*\n)*", re.M)
    if not line.search(text):
        sys.exit("oike_sim_hold: oike2007_sim.yaml has no camera_set.align_s; update this script")
    text = line.sub("" if sys.argv[5] == "none" else f"  align_s: {float(sys.argv[5])}\n", text, count=1)
open(sys.argv[2], "w").write(text)
PY

echo "oike_sim_hold: $runs runs of $seconds s, render $render, clock $clock, PTU query '${query}', align_s ${align} ($(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg))"
printf '%4s %9s %9s %9s %9s %9s %9s %9s %9s %s\n' run held_s in_view central stale cycles table1 age_ms wall_s stop
held_all=0
for k in $(seq 1 "$runs"); do
  dir="$out/run$k"
  mkdir -p "$dir"
  start=$(date +%s.%N)
  "$saccade" run "$out/run.yaml" --duration "$seconds" --clock "$clock" --out "$dir" >"$dir/stdout" 2>&1 || true
  wall=$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$start" "$(date +%s.%N)")
  if [[ ! -f "$dir/summary.json" ]]; then
    echo "oike_sim_hold: run $k wrote no summary.json (see $dir/stdout)" >&2
    continue
  fi
  python3 - "$dir/summary.json" "$k" "$wall" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
g = s["ground_truth"]
t1 = next(iter(s["table1"].values()))["avg_deg"] if "table1" in s else float("nan")
age = s["camera_set"].get("frame_age_s")  # the mean age of the frames read, both cameras
age_ms = 1e3 * (age["left"]["mean"] + age["right"]["mean"]) / 2 if age else float("nan")
print(f'{sys.argv[2]:>4} {g["held_s"]:9.2f} {g["in_view_fraction"]["both"]:9.3f} {g["central_third_fraction"]:9.3f} '
      f'{s["camera_set"]["reads_with_stale_frames"]:9d} {s["cycles"]:9d} {t1:9.3f} {age_ms:9.1f} {float(sys.argv[3]):9.1f} {s["stop_reason"]}')
PY
  if python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["ground_truth"]["kept_in_view"] else 1)' "$dir/summary.json"; then
    held_all=$((held_all + 1))
  fi
done
echo "oike_sim_hold: $held_all of $runs $clock-clock runs kept the target in both images for all $seconds s (outputs in $out)"
