#!/usr/bin/env bash
# Tracker accuracy benchmark: for each scripted scenario of the synthetic Azure Kinect,
# synthesizes FRAMES noisy WFOV depth frames (default 300), tracks the scenario's object
# from its first true pose, and prints translation / rotation RMSE, maximum errors, lost
# frames and per-frame time; one JSON line per scenario at the end.
# Usage: tools/bench/track_accuracy.sh [BUILD_DIR] [FRAMES]   (default build/release, 300)
set -euo pipefail
build=${1:-build/release}
frames=${2:-300}
vkloco="$build/tools/vkloco"
models="$(cd "$(dirname "$0")/../../assets/models" && pwd)"
[ -x "$vkloco" ] || { echo "track_accuracy: no $vkloco; build first (cmake --build --preset release)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf "%-16s %-9s %7s %9s %10s %9s %10s %6s %9s %9s %9s\n" scenario object frames "rmse mm" "rmse deg" "max mm" "max deg" lost degraded "ms med" "ms p95"
json=()
# lab-walk is left out: its unwinder is mostly out of view or range (a mapping walk).
for scenario in bobbin-handheld bobbin-robot unwinder-orbit fuselage-walkin; do
  log="$work/$scenario.log"
  fail() { echo "track_accuracy: $1 failed for $scenario:" >&2; cat "$log" >&2; exit 1; }
  "$vkloco" synth --scenario "$scenario" --frames "$frames" --depth-only --out "$work/$scenario" >"$log" 2>&1 ||
    fail "vkloco synth"
  object=$(awk '!/^#/ {print $2; exit}' "$work/$scenario/objects.txt")
  "$vkloco" track --sequence "$work/$scenario" --model "$models/$object.glb" --init-from-groundtruth \
    --out "$work/$scenario-track" >"$log" 2>&1 || fail "vkloco track"
  line=$(python3 - "$work/$scenario-track/summary.json" "$scenario" "$object" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); o = s["objects"][sys.argv[3]]
print("%-16s %-9s %7d %9.2f %10.3f %9.2f %10.3f %6d %9d %9.2f %9.2f" % (sys.argv[2], sys.argv[3], s["frames"],
      1000 * o["rmse_t_m"], o["rmse_r_deg"], 1000 * o["max_t_m"], o["max_r_deg"], o["lost_frames"],
      o["degraded_frames"], s["ms_median"], s["ms_p95"]))
print(json.dumps({"scenario": sys.argv[2], "object": sys.argv[3], "frames": s["frames"], "device": s["device"],
                  "rmse_t_m": o["rmse_t_m"], "rmse_r_deg": o["rmse_r_deg"], "max_t_m": o["max_t_m"],
                  "max_r_deg": o["max_r_deg"], "lost_frames": o["lost_frames"],
                  "degraded_frames": o["degraded_frames"], "ms_median": s["ms_median"],
                  "ms_p95": s["ms_p95"]}))
PY
)
  # The table row, then the JSON line (no head/tail: with pipefail a closed pipe fails).
  printf '%s\n' "${line%%$'\n'*}"
  json+=("${line##*$'\n'}")
done
printf "%s\n" "${json[@]}"
