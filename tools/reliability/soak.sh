#!/usr/bin/env bash
# The soak of issue 12 (item 6), outside CI: tools/reliability/soak.sh OUT [FRAMES]
#   1. OUT/sequence: `vkloco synth --scenario bobbin-handheld --frames 100` (3.3 s of a
#      hand-held camera following the bobbin rolled through the lab, with colour), made
#      once and kept for later runs;
#   2. OUT/soak: vkloco-soak over it, forwards and backwards, for FRAMES
#      frames (default 30000, 24 min on the loaded 2-core development machine):
#      samples.csv, summary.json, soak.log;
#   3. OUT/validation: 300 frames of it with the Khronos validation layer on (object
#      lifetimes included), which must report nothing, not even at the device's
#      destruction.
# Builds what it runs in the release tree. Exits 1 when the memory grew by more than 1 %
# after the warm-up or the layer reported anything. Its figures go in the README's
# "Reliability" section; ctest's reliability.SoakUnderValidation is a 50-frame run of step 3.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 OUT [FRAMES]" >&2; exit 2; }
out=$(realpath -m "$1")
frames=${2:-30000}
cd "$(dirname "$0")/../.."
cmake --build --preset release -j1 --target vkloco vkloco-soak >/dev/null
bin=build/release/tools
mkdir -p "$out/soak" "$out/validation"
if [ ! -f "$out/sequence/objects.txt" ]; then
  "$bin/vkloco" synth --scenario bobbin-handheld --frames 100 --out "$out/sequence" --overwrite
fi
model=assets/models/bobbin.glb
status=0
"$bin/reliability/vkloco-soak" --sequence "$out/sequence" --model "$model" --frames "$frames" \
  --out "$out/soak" 2> >(tee "$out/soak/soak.log" >&2) || status=1
VKLOCO_VALIDATION=1 "$bin/reliability/vkloco-soak" --sequence "$out/sequence" --model "$model" --frames 300 \
  --sample-every 50 --validation --out "$out/validation" || status=1
exit $status
