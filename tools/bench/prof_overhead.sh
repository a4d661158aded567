#!/usr/bin/env bash
# What profiling costs a frame: `vkloco-prof run` on the same scenario with --timing off
# (no regions, no queries: frame times only), submissions (regions named, each
# submission's submit and wait timed on the CPU, no queries) and timestamps (timestamp
# and pipeline statistics queries around every region), ROUNDS times in turn so that the
# machine's load hits all three alike. Prints each run's median and p95 frame time and
# keeps the JSON reports (and the last timestamps run's trace) in OUT.
# Usage: tools/bench/prof_overhead.sh BUILD_DIR [FRAMES] [ROUNDS] [SCENARIO] [OUT]
set -euo pipefail
build=${1:?usage: prof_overhead.sh BUILD_DIR [FRAMES] [ROUNDS] [SCENARIO] [OUT]}
frames=${2:-60}
rounds=${3:-2}
scenario=${4:-bobbin-handheld}
out=${5:-$(mktemp -d)}
prof="$build/tools/vkloco-prof"
[ -x "$prof" ] || { echo "prof_overhead: no $prof; build first (cmake --build --preset release)" >&2; exit 1; }
mkdir -p "$out"
for round in $(seq 1 "$rounds"); do
  for timing in off submissions timestamps; do
    json="$out/$timing-$round.json"
    "$prof" run --scenario "$scenario" --frames "$frames" --warmup 5 --timing "$timing" --json "$json" \
      --trace "$out/trace-$timing.json" > "$out/$timing-$round.txt" 2> /dev/null
    python3 - "$json" "$timing" "$round" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
f = r["frame_ms"]
print(f"round {sys.argv[3]} {sys.argv[2]:12s} frame median {f['median']:7.2f} ms  p95 {f['p95']:7.2f} ms  "
      f"submissions/frame {r['submissions_per_frame']:.1f}  ({r['device']})")
PY
  done
done
echo "reports in $out"
