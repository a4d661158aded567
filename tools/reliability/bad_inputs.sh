#!/usr/bin/env bash
# Bad input through the command line (issue 12, item 3), outside CI: every bad file that
# tests/cli/make_bad_inputs.sh makes, and the committed ones of tests/data/bad_inputs,
# through the commands that read them; ctest runs a part of these (tests/cli/bad_inputs.cmake).
# Each must exit with status 1 within 60 s, print a message naming the file that matches
# the expectation, and leave no file in its output folder. Prints a line per case and a
# total; exits 1 when any case fails. Usage: tools/reliability/bad_inputs.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
vkloco=$build/tools/vkloco
work=$(mktemp -d "${TMPDIR:-/tmp}/vkloco_bad_inputs.XXXXXX")
trap 'rm -rf "$work"' EXIT
export VKLOCO_VALIDATION=1 LP_NUM_THREADS=2
"$vkloco" synth --scenario bobbin-handheld --frames 3 --out "$work/good" >/dev/null 2>&1
sh tests/cli/make_bad_inputs.sh "$work/good" "$PWD" "$work/bad" >/dev/null
bad=$work/bad
data=tests/data/bad_inputs
bobbin=assets/models/bobbin.glb
failures=0
cases=0

# expect NAME REGEX COMMAND...: runs the command with its output folder $work/out/NAME.
expect() {
  local name=$1 regex=$2
  shift 2
  local out=$work/out/$name
  mkdir -p "$out"
  local rc=0
  timeout 60 "$@" > "$work/$name.log" 2>&1 || rc=$?
  local files
  files=$(find "$out" -type f | wc -l)
  cases=$((cases + 1))
  if [ "$rc" = 1 ] && grep -Eq -- "$regex" "$work/$name.log" && [ "$files" = 0 ]; then
    echo "ok   $name"
  else
    failures=$((failures + 1))
    echo "FAIL $name: exit $rc, $files files left, output: $(tail -c 300 "$work/$name.log")"
  fi
}
track() { expect "$1" "$2" "$vkloco" track --sequence "$bad/$1" --model $bobbin --init-from-groundtruth --overlays --out "$work/out/$1"; }
slam() { expect "slam_$1" "$2" "$vkloco" slam --sequence "$bad/$1" --out "$work/out/slam_$1"; }

for s in missing_depth_frame truncated_depth_png depth_png_8bit_colour depth_png_wrong_size depth_png_huge_header \
         depth_png_is_text; do
  track $s "$s/(depth.txt:4: listed image|depth/0.033333.png: )"
  slam $s "$s/(depth.txt:4: listed image|depth/0.033333.png: )"
done
slam truncated_rgb_png "truncated_rgb_png/rgb/0.033333.png: the header's 1280x720 image"
for s in truncated_calibration calibration_is_a_png calibration_fx_nan calibration_fx_overflow calibration_fy_negative \
         calibration_huge_width; do
  track $s "$s/calibration.json: (malformed JSON|depth.f[xy] must|depth.width must)"
done
track depth_list_is_a_png "depth_list_is_a_png/depth.txt:1: expected 2 fields"
track truncated_objects "truncated_objects/objects.txt:1: expected 9 fields"
track groundtruth_nan "groundtruth_nan/groundtruth.txt:2: field 2 must be a finite number"
track truncated_imu "truncated_imu/imu.txt:1: expected 7 fields"
for model in "$bad/truncated_bobbin.glb" $data/huge_count.ply $data/huge_count.gltf "$work/good/rgb.txt"; do
  name=model_$(basename "$model")
  expect "$name" "$(basename "$model"): " "$vkloco" track --sequence "$work/good" --model "$model" \
    --init-from-groundtruth --out "$work/out/$name"
done
expect pose_file_is_a_png "0.000000.png:1: field 1 must be a finite number, got '\\\\x89PNG'" "$vkloco" track \
  --sequence "$work/good" --model $bobbin --init "$work/good/rgb/0.000000.png" --out "$work/out/pose_file_is_a_png"
expect map_show_truncated "truncated_map.vklm: the map is damaged" "$vkloco" map show "$bad/truncated_map.vklm"
expect slam_prior_map_truncated "truncated_map.vklm: the map is damaged" "$vkloco" slam --sequence "$work/good" \
  --mode localization --map "$bad/truncated_map.vklm" --out "$work/out/slam_prior_map_truncated"
expect map_build_truncated_depth "truncated_depth_png/depth/0.033333.png" "$vkloco" map build \
  --sequence "$bad/truncated_depth_png" --out "$work/out/map_build_truncated_depth/map.db"
expect view_truncated_depth "truncated_depth_png/depth/0.033333.png" "$vkloco" view \
  --sequence "$bad/truncated_depth_png" --frame 1 --screenshot "$work/out/view_truncated_depth/shot.png"
expect eval_truncated "truncated_trajectory.txt:2: expected 8 fields" "$vkloco" eval ate \
  "$work/good/groundtruth.txt" "$bad/truncated_trajectory.txt"
expect eval_png "0.000000.png:1: expected 8 fields" "$vkloco" eval ate "$work/good/groundtruth.txt" \
  "$work/good/rgb/0.000000.png"
expect mission_truncated "truncated_mission.json:7: not valid JSON" "$vkloco" mission "$bad/truncated_mission.json" \
  --perception oracle --out "$work/out/mission_truncated"
expect calibration_show_png "0.000000.png: malformed JSON" "$vkloco" calibration show "$work/good/rgb/0.000000.png"
expect synth_calibration_nan "calibration_fx_nan/calibration.json: malformed JSON" "$vkloco" synth --scenario lab-walk \
  --frames 1 --calibration "$bad/calibration_fx_nan/calibration.json" --out "$work/out/synth_calibration_nan"
echo "bad inputs: $((cases - failures))/$cases cases gave exit 1, a message naming the file and no output"
[ "$failures" = 0 ]
