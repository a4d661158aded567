#!/usr/bin/env bash
# SLAM benchmark on the public ICL-NUIM living room 1 micro cut (211 frames, shared/data):
# converts it into a sequence folder as the scorers lay it out (RGB as PNG, stamps 1 + i/30
# s, pinhole calibration.json, depth in mm, groundtruth.txt from Open3D's .log), once as it
# is and once with the central third of the columns of every depth image zeroed, and runs
# `vkloco bench slam` (vkloco's SLAM beside OpenCV's RgbdICPOdometry) on both. Prints both
# tables and then one JSON line per variant, with its name added.
# Usage: tools/bench/slam_icl.sh [BUILD_DIR] [DATA_DIR] [REPEATS]
#   (default build/release, ../shared/data/icl_livingroom1_micro, 1 run per variant)
set -euo pipefail
build=${1:-build/release}
root="$(cd "$(dirname "$0")/../.." && pwd)"
data=${2:-$root/../shared/data/icl_livingroom1_micro}
repeats=${3:-1}
vkloco="$build/tools/vkloco"
[ -x "$vkloco" ] || { echo "slam_icl: no $vkloco; build first (cmake --build --preset release)" >&2; exit 1; }
[ -f "$data/open3d_trajectory.log" ] || { echo "slam_icl: no ICL-NUIM data in $data" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
import=(import redwood --images "$data/image" --depth "$data/depth" --log "$data/open3d_trajectory.log"
        --intrinsics "$data/camera_primesense.json")
"$vkloco" "${import[@]}" --out "$work/icl" >/dev/null 2>"$work/import.log" ||
  { cat "$work/import.log" >&2; exit 1; }
"$vkloco" "${import[@]}" --zero-central-third --out "$work/icl_masked" >/dev/null 2>"$work/import.log" ||
  { cat "$work/import.log" >&2; exit 1; }
json=()
for variant in icl icl_masked; do
  for ((run = 1; run <= repeats; ++run)); do
    echo "== $variant$( [ "$variant" = icl_masked ] && echo " (central third of the depth columns zeroed)"), run $run of $repeats"
    "$vkloco" bench slam --sequence "$work/$variant" >"$work/$variant.out" 2>"$work/$variant.err" ||
      { cat "$work/$variant.err" >&2; exit 1; }
    head -n -1 "$work/$variant.out"
    json+=("$(tail -n 1 "$work/$variant.out" | sed "s/^{/{\"variant\":\"$variant\",\"run\":$run,/")")
  done
done
printf '%s\n' "${json[@]}"
