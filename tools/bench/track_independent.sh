#!/usr/bin/env bash
# Tracker accuracy on frames the tracker did not render itself: `vkloco synth
# --depth-source raycast` casts every pixel's exact ray (pinhole, or the WFOV lens model)
# against the models as they are in their files, unsubdivided, while the tracker renders
# its own subdivided copy with the GPU renderer. A bias that the renderer shares with the
# tracker cannot cancel here. For blocks-approach (a piecewise-planar object against a
# wall, touched by unmodelled boxes), bobbin-handheld (on the floor, hands on the rims)
# and bobbin-insertion (the bobbin rolled into the unwinder, both tracked), through the pinhole 640x480 and the WFOV 512x512 camera, noise-free (no noise,
# dropouts or mixed pixels; 0.1 mm depth units, so that quantization stays far below
# the errors measured) and noisy (the default sensor noise, 1 mm units), it synthesizes
# FRAMES frames (default 100), tracks every object of the scenario together from its
# first true pose and prints RMSE, maximum errors, lost frames and time per frame per
# object; one JSON line per object and run at the end.
# Options after FRAMES go to `vkloco track` (e.g. --robust tukey --robust-scale 0.001).
# SEQUENCES=DIR keeps the sequences in DIR and reuses those already there with as many
# frames, so that several tracker options can be compared on the same frames.
# Usage: tools/bench/track_independent.sh BUILD_DIR [FRAMES] [TRACK_OPTION...]
set -euo pipefail
build=${1:?usage: track_independent.sh BUILD_DIR [FRAMES] [TRACK_OPTION...]}
frames=${2:-100}
shift $(( $# >= 2 ? 2 : 1 ))
track_options=("$@")
vkloco="$build/tools/vkloco"
assets="$(cd "$(dirname "$0")/../../assets" && pwd)"
[ -x "$vkloco" ] || { echo "track_independent: no $vkloco; build first (cmake --build --preset release)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sequences=${SEQUENCES:-$work/sequences}
mkdir -p "$sequences"

calibration_of() {
  case $1 in
    pinhole) echo "$assets/calibrations/pinhole_640x480.json" ;;
    wfov) echo "$assets/calibrations/azure_kinect_wfov_2x2binned.json" ;;
  esac
}
noise_options_of() {
  case $1 in
    free) echo "--noise-free --depth-scale 0.0001" ;;
    noisy) echo "" ;;
  esac
}

printf "%-16s %-8s %-6s %-9s %7s %9s %10s %9s %10s %6s %9s\n" scenario camera noise object frames "rmse mm" \
  "rmse deg" "max mm" "max deg" lost "ms med"
json=()
for scenario in blocks-approach bobbin-handheld bobbin-insertion; do
  for camera in pinhole wfov; do
    for noise in free noisy; do
      run="$scenario-$camera-$noise"
      sequence="$sequences/$run"
      log="$work/$run.log"
      fail() { echo "track_independent: $1 failed for $run:" >&2; cat "$log" >&2; exit 1; }
      if [ "$(grep -vc '^#' "$sequence/depth.txt" 2>/dev/null || true)" != "$frames" ]; then
        # shellcheck disable=SC2046  # the noise options are separate words
        "$vkloco" synth --scenario "$scenario" --frames "$frames" --depth-only --depth-source raycast \
          --calibration "$(calibration_of "$camera")" $(noise_options_of "$noise") --out "$sequence" --overwrite \
          >"$log" 2>&1 || fail "vkloco synth"
      fi
      # Every object with ground truth, in order of appearance, tracked in one run.
      mapfile -t objects < <(awk '!/^#/ && !seen[$2]++ {print $2}' "$sequence/objects.txt")
      models=()
      for object in "${objects[@]}"; do models+=(--model "$assets/models/$object.glb"); done
      "$vkloco" track --sequence "$sequence" "${models[@]}" --init-from-groundtruth \
        --out "$work/$run-track" "${track_options[@]}" >"$log" 2>&1 || fail "vkloco track"
      lines=$(python3 - "$work/$run-track/summary.json" "$scenario" "$camera" "$noise" \
        "${track_options[*]:-}" "${objects[@]}" <<'PY'
import json, sys
summary_file, scenario, camera, noise, options = sys.argv[1:6]
s = json.load(open(summary_file))
rows, records = [], []
for name in sys.argv[6:]:
    o = s["objects"][name]
    rows.append("%-16s %-8s %-6s %-9s %7d %9.2f %10.3f %9.2f %10.3f %6d %9.2f" % (scenario, camera, noise, name,
                s["frames"], 1000 * o["rmse_t_m"], o["rmse_r_deg"], 1000 * o["max_t_m"], o["max_r_deg"],
                o["lost_frames"], s["ms_median"]))
    records.append(json.dumps({"scenario": scenario, "camera": camera, "noise": noise, "depth_source": "raycast",
                               "object": name, "objects": len(sys.argv) - 6, "track_options": options,
                               "frames": s["frames"], "device": s["device"],
                               "rmse_t_m": o["rmse_t_m"], "rmse_r_deg": o["rmse_r_deg"], "max_t_m": o["max_t_m"],
                               "max_r_deg": o["max_r_deg"], "lost_frames": o["lost_frames"],
                               "ms_median": s["ms_median"]}))
print("\n".join(rows + records))
PY
)
      # The table rows now, the JSON lines at the end (no head/tail: with pipefail a closed
      # pipe fails).
      mapfile -t out <<<"$lines"
      printf '%s\n' "${out[@]:0:${#objects[@]}}"
      json+=("${out[@]:${#objects[@]}}")
    done
  done
done
printf "%s\n" "${json[@]}"
