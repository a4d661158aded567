#!/usr/bin/env bash
# The README's "where the time goes" figures, one prepared script for any machine (a GPU
# one too: pass --device through VKLOCO_DEVICE): `vkloco-prof run --overhead` (pipelines
# under profiling off, per submission and with timestamps take turns on every frame; the
# cost of each is the median of its per-frame differences from off), then one profile
# with timestamps and one per submission, each with the tracker's frame as a submission
# per ICP step and as one submission (--submission), ROUNDS times, and `vkloco bench
# track` (both frame paths side by side) where the vkloco program is built. Reports
# (JSON), tables and the last traces go to OUT.
# Usage: tools/bench/where_the_time_goes.sh BUILD_DIR [FRAMES] [ROUNDS] [SCENARIO] [OUT]
set -euo pipefail
build=${1:?usage: where_the_time_goes.sh BUILD_DIR [FRAMES] [ROUNDS] [SCENARIO] [OUT]}
frames=${2:-100}
rounds=${3:-1}
scenario=${4:-bobbin-handheld}
out=${5:-$(mktemp -d)}
prof="$build/tools/vkloco-prof"
[ -x "$prof" ] || { echo "where_the_time_goes: no $prof; build first (cmake --build --preset release)" >&2; exit 1; }
mkdir -p "$out"
for round in $(seq 1 "$rounds"); do
  echo "== round $round: load average $(cut -d' ' -f1-3 /proc/loadavg)"
  "$prof" run --scenario "$scenario" --frames "$frames" --warmup 5 --overhead --json "$out/overhead-$round.json" \
    2> /dev/null | tee "$out/overhead-$round.txt"
  for timing in timestamps submissions; do
    for submission in per-step one; do
      name="$timing-$submission-$round"
      "$prof" run --scenario "$scenario" --frames "$frames" --warmup 5 --timing "$timing" --submission "$submission" \
        --json "$out/$name.json" --csv "$out/$name.csv" --trace "$out/trace-$timing-$submission.json" \
        2> /dev/null | tee "$out/$name.txt"
    done
  done
done
vkloco="$build/tools/vkloco"
if [ -x "$vkloco" ]; then
  "$vkloco" --json bench track --frames 60 2> /dev/null | tee "$out/bench-track.json"
else
  echo "no $vkloco: vkloco bench track skipped"
fi
echo "reports in $out"
