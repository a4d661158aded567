#!/usr/bin/env bash
# The enriched map's benchmark (issue 9's targets): WALKS mapping walks of the synthetic lab
# (`vkloco synth --scenario lab-map`, seeds 1..WALKS, FRAMES frames each), each built into a
# map (`vkloco map build`), the unwinder registered into it without a guess (`vkloco map
# register`) and its waypoints carried over (`vkloco map waypoints`), all scored against
# the walk's ground truth; then as many partial walks (lab-map-partial, PARTIAL_FRAMES
# frames), whose registration must be refused. Prints one line per walk and a JSON summary.
# Usage: tools/bench/map_registration.sh [BUILD_DIR] [WALKS] [FRAMES] [PARTIAL_FRAMES]
#   (default build/release, 10 walks, 540 frames (the unwinder's three sides), 330 frames)
set -euo pipefail
build=${1:-build/release}
walks=${2:-10}
frames=${3:-540}
partial_frames=${4:-330}
root="$(cd "$(dirname "$0")/../.." && pwd)"
vkloco="$build/tools/vkloco"
[ -x "$vkloco" ] || { echo "map_registration: no $vkloco; build first (cmake --build --preset release)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
json_number() { sed -n "s/.*\"$1\":\([-0-9.e+]*\).*/\1/p" | head -1; }
results=()
for ((seed = 1; seed <= walks; ++seed)); do
  "$vkloco" synth --scenario lab-map --frames "$frames" --seed "$seed" --out "$work/walk" --overwrite >/dev/null 2>&1
  build_json=$("$vkloco" --json map build --sequence "$work/walk" --out "$work/map.db" --overwrite 2>/dev/null | grep "^{" | tail -1)
  register_json=$("$vkloco" --json map register --map "$work/map.db" --model "$root/assets/models/unwinder.glb" \
                  --name unwinder 2>"$work/register.err" | grep "^{" | tail -1) || true
  status=$(echo "$register_json" | sed -n 's/.*"status":"\([a-z-]*\)".*/\1/p')
  waypoint_max=null
  if [ "$status" = registered ]; then
    waypoint_max=$("$vkloco" --json map waypoints --map "$work/map.db" --file "$root/assets/waypoints/unwinder.json" |
                   grep "^{" | tail -1 | grep -o '"error_m":[-0-9.e+]*' | cut -d: -f2 | sort -g | tail -1)
  fi
  ate=$(echo "$build_json" | json_number ate_m)
  et=$(echo "$register_json" | json_number error_t_m)
  er=$(echo "$register_json" | json_number error_r_deg)
  fit=$(echo "$register_json" | json_number fitness)
  ms=$(echo "$register_json" | json_number ms)
  printf 'walk %2d: map ATE %s m; unwinder %s, error %s m / %s deg, fitness %s, %s ms; waypoints at most %s m off\n' \
    "$seed" "$ate" "${status:-error}" "${et:-?}" "${er:-?}" "${fit:-?}" "${ms:-?}" "$waypoint_max"
  results+=("{\"seed\":$seed,\"ate_m\":${ate:-null},\"status\":\"${status:-error}\",\"error_t_m\":${et:-null},\"error_r_deg\":${er:-null},\"fitness\":${fit:-null},\"register_ms\":${ms:-null},\"waypoint_error_max_m\":$waypoint_max}")
done
refused=0
for ((seed = 1; seed <= walks; ++seed)); do
  "$vkloco" synth --scenario lab-map-partial --frames "$partial_frames" --seed "$seed" --out "$work/partial" \
    --overwrite >/dev/null 2>&1
  "$vkloco" map build --sequence "$work/partial" --out "$work/partial.db" --overwrite >/dev/null 2>&1
  if "$vkloco" map register --map "$work/partial.db" --model "$root/assets/models/unwinder.glb" --name unwinder \
       >/dev/null 2>"$work/partial.err"; then
    echo "partial walk $seed: REGISTERED (should be refused)"
  else
    refused=$((refused + 1))
    echo "partial walk $seed: refused: $(sed 's/^vkloco: error: //' "$work/partial.err" | cut -c1-160)"
  fi
done
joined=$(IFS=,; echo "${results[*]}")
echo "{\"walks\":[$joined],\"partial_walks\":$walks,\"partial_refused\":$refused,\"frames\":$frames,\"partial_frames\":$partial_frames}"
