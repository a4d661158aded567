#!/usr/bin/env bash
# Tracker accuracy benchmark: for each scripted scenario of the synthetic Azure Kinect,
# synthesizes FRAMES noisy WFOV depth frames (default 300), tracks every object of the
# scenario together from its first true pose (bobbin-insertion: the bobbin and the
# unwinder), and prints translation / rotation RMSE, maximum errors, lost frames and
# per-frame time per object; one JSON line per object at the end.
# Usage: tools/bench/track_accuracy.sh [BUILD_DIR] [FRAMES]   (default build/release, 300)
set -euo pipefail
build=${1:-build/release}
frames=${2:-300}
vkloco="$build/tools/vkloco"
models_dir="$(cd "$(dirname "$0")/../../assets/models" && pwd)"
[ -x "$vkloco" ] || { echo "track_accuracy: no $vkloco; build first (cmake --build --preset release)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf "%-16s %-9s %7s %9s %10s %9s %10s %6s %9s %9s %9s\n" scenario object frames "rmse mm" "rmse deg" "max mm" "max deg" lost degraded "ms med" "ms p95"
json=()
# lab-walk is left out: its unwinder is mostly out of view or range (a mapping walk).
for scenario in bobbin-handheld bobbin-robot unwinder-orbit fuselage-walkin bobbin-insertion; do
  log="$work/$scenario.log"
  fail() { echo "track_accuracy: $1 failed for $scenario:" >&2; cat "$log" >&2; exit 1; }
  "$vkloco" synth --scenario "$scenario" --frames "$frames" --depth-only --out "$work/$scenario" >"$log" 2>&1 ||
    fail "vkloco synth"
  # Every object with ground truth, in order of appearance, tracked in one run.
  mapfile -t objects < <(awk '!/^#/ && !seen[$2]++ {print $2}' "$work/$scenario/objects.txt")
  models=()
  for object in "${objects[@]}"; do models+=(--model "$models_dir/$object.glb"); done
  "$vkloco" track --sequence "$work/$scenario" "${models[@]}" --init-from-groundtruth \
    --out "$work/$scenario-track" >"$log" 2>&1 || fail "vkloco track"
  lines=$(python3 - "$work/$scenario-track/summary.json" "$scenario" "${objects[@]}" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); scenario = sys.argv[2]
rows, records = [], []
for name in sys.argv[3:]:
    o = s["objects"][name]
    rows.append("%-16s %-9s %7d %9.2f %10.3f %9.2f %10.3f %6d %9d %9.2f %9.2f" % (scenario, name, s["frames"],
                1000 * o["rmse_t_m"], o["rmse_r_deg"], 1000 * o["max_t_m"], o["max_r_deg"], o["lost_frames"],
                o["degraded_frames"], s["ms_median"], s["ms_p95"]))
    records.append(json.dumps({"scenario": scenario, "object": name, "objects": len(sys.argv) - 3,
                               "frames": s["frames"], "device": s["device"],
                               "rmse_t_m": o["rmse_t_m"], "rmse_r_deg": o["rmse_r_deg"], "max_t_m": o["max_t_m"],
                               "max_r_deg": o["max_r_deg"], "lost_frames": o["lost_frames"],
                               "degraded_frames": o["degraded_frames"], "ms_median": s["ms_median"],
                               "ms_p95": s["ms_p95"]}))
print("\n".join(rows + records))
PY
)
  # The table rows now, the JSON lines at the end (no head/tail: with pipefail a closed
  # pipe fails).
  mapfile -t out <<<"$lines"
  printf '%s\n' "${out[@]:0:${#objects[@]}}"
  json+=("${out[@]:${#objects[@]}}")
done
printf "%s\n" "${json[@]}"
