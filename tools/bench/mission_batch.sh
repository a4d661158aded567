#!/usr/bin/env bash
# The mission benchmark (issue 10's targets): STARTS independent missions per robot profile,
# one process each, addressed by its seed (the start's draw, the floor's friction, the
# sensor's noise), run by GNU parallel, then tabulated per profile: inserted, inserted
# without a collision, mission time (simulated), re-grasps, wall time. Every run's report
# folder stays in OUT/PROFILE-SEED; OUT/results.jsonl holds one summary line per run, and
# OUT/joblog.txt parallel's record of each process (exit status, wall time).
# Usage: tools/bench/mission_batch.sh [BUILD_DIR] [STARTS] [PERCEPTION] [MISSION] [JOBS] [OUT]
#   (default build/release, 10 starts, oracle, assets/missions/bobbin.json, one job per core,
#    OUT a new temporary folder)
# The same batch on a cluster is a job array, one task per seed: tools/bench/mission_batch.slurm.
set -euo pipefail
build=${1:-build/release}
starts=${2:-10}
perception=${3:-oracle}
root="$(cd "$(dirname "$0")/../.." && pwd)"
mission=${4:-$root/assets/missions/bobbin.json}
jobs=${5:-$(nproc)}
out=${6:-$(mktemp -d)}
vkloco="$build/tools/vkloco"
[ -x "$vkloco" ] || { echo "mission_batch: no $vkloco; build first (cmake --build --preset release)" >&2; exit 1; }
command -v parallel >/dev/null || { echo "mission_batch: GNU parallel is missing (Debian: parallel; tools/setup.sh installs it)" >&2; exit 1; }
mkdir -p "$out"
# Missions with the real perception share the lab's enriched map: build it once, first.
if [ "$perception" = real ]; then "$vkloco" mission "$mission" --seed 0 --out "$out/warm-up" --overwrite >/dev/null 2>&1 || true; fi
parallel --jobs "$jobs" --halt never --joblog "$out/joblog.txt" \
  "'$vkloco' --json mission '$mission' --perception $perception --profile {1} --seed {2} --out '$out/{1}-{2}' --overwrite 2>/dev/null | grep '^{' | sed 's/^{/{\"run_profile\":\"{1}\",\"run_seed\":{2},/'" \
  ::: hrp5p hrp2kai ::: $(seq 0 $((starts - 1))) > "$out/results.jsonl" || true
json_field() { sed -n "s/.*\"$1\":\([^,}]*\).*/\1/p"; }
printf '%-8s %6s %9s %14s %10s %10s %9s\n' profile runs inserted "no collision" "time (s)" regrasps "wall (s)"
for profile in hrp5p hrp2kai; do
  lines=$(grep "\"run_profile\":\"$profile\"" "$out/results.jsonl" || true)
  runs=$(printf '%s\n' "$lines" | grep -c . || true)
  inserted=$(printf '%s\n' "$lines" | grep -c '"inserted":true' || true)
  clean=$(printf '%s\n' "$lines" | grep '"inserted":true' | grep -c '"collisions":0,' || true)
  mean() { awk '{ s += $1; n++ } END { if (n) printf "%.1f", s / n; else printf "-" }'; }
  time=$(printf '%s\n' "$lines" | json_field mission_time_s | mean)
  regrasps=$(printf '%s\n' "$lines" | json_field regrasps | mean)
  wall=$(printf '%s\n' "$lines" | json_field wall_time_s | mean)
  printf '%-8s %6s %9s %14s %10s %10s %9s\n' "$profile" "$runs" "$inserted" "$clean" "$time" "$regrasps" "$wall"
done
echo "runs: $out (results.jsonl, one report folder per run)"
