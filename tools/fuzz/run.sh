#!/usr/bin/env bash
# Builds the fuzz preset and runs each fuzz target (fuzz/README.md) for a bounded time:
# libFuzzer on the target's seed corpus and regressions (read only) and a scratch corpus
# that grows, with a per-input time limit and a memory limit. Prints per target the
# executions, executions per second and coverage (libFuzzer's cov: edges, ft: features, from
# its final stats), writes them to summary.json and summary.csv in the run folder, and exits
# non-zero when any target found a crash, a leak, a timeout or an out-of-memory, naming the
# input libFuzzer saved.
# Usage: tools/fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]   (default 60 s, every target)
# Environment: VKLOCO_FUZZ_RUNS stop a target after that many executions, if its time has
#                               not run out first (the issue's 10^6: VKLOCO_FUZZ_RUNS=1000000);
#              VKLOCO_FUZZ_OUT  the run folder (default build/fuzz-runs/<UTC time>);
#              VKLOCO_FUZZ_JOBS build jobs (default: ninja's); VKLOCO_FUZZ_RSS_MB (2048).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
shift || true
[[ $seconds =~ ^[0-9]+$ && $seconds -gt 0 ]] || { echo "run.sh: SECONDS_PER_TARGET must be a positive integer, got '$seconds'" >&2; exit 2; }
rss_mb=${VKLOCO_FUZZ_RSS_MB:-2048}
runs=${VKLOCO_FUZZ_RUNS:-}
[[ -z $runs || $runs =~ ^[0-9]+$ ]] || { echo "run.sh: VKLOCO_FUZZ_RUNS must be a number of executions, got '$runs'" >&2; exit 2; }

all_targets=()
for corpus in fuzz/corpus/*/; do all_targets+=("$(basename "$corpus")"); done
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")
for target in "${targets[@]}"; do
  [ -d "fuzz/corpus/$target" ] || { echo "run.sh: no target '$target' (known: ${all_targets[*]})" >&2; exit 2; }
done

[ -f build/fuzz/build.ninja ] || cmake --preset fuzz >/dev/null
cmake --build --preset fuzz ${VKLOCO_FUZZ_JOBS:+-j "$VKLOCO_FUZZ_JOBS"}

out=${VKLOCO_FUZZ_OUT:-build/fuzz-runs/$(date -u +%Y%m%dT%H%M%SZ)}
mkdir -p "$out"
out=$(cd "$out" && pwd)
csv="$out/summary.csv"
echo "target,seconds,executions,exec_per_s,cov,ft,corpus_added,peak_rss_mb,status,input" >"$csv"
json_rows=()
failed=0
printf '%-13s %12s %9s %7s %7s %s\n' target executions exec/s cov ft status
for target in "${targets[@]}"; do
  binary=build/fuzz/fuzz/vkloco_fuzz_$target
  scratch="$out/corpus/$target"
  artifacts="$out/artifacts/$target"
  mkdir -p "$scratch" "$artifacts"
  seeds=("fuzz/corpus/$target")
  [ -d "fuzz/regressions/$target" ] && seeds+=("fuzz/regressions/$target")
  log="$out/$target.log"
  # New inputs go to the first folder only (the scratch corpus); the repository's stay as they are.
  status=ok
  "$binary" -max_total_time="$seconds" ${runs:+-runs="$runs"} -timeout=5 -rss_limit_mb="$rss_mb" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$scratch" "${seeds[@]}" >"$log" 2>&1 || status=failed
  stat() { sed -n "s/^stat::$1: *//p" "$log" | tail -n 1; }
  executions=$(stat number_of_executed_units)
  exec_per_s=$(stat average_exec_per_sec)
  added=$(stat new_units_added)
  rss=$(stat peak_rss_mb)
  coverage=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -n 1 || true)
  cov=$(echo "$coverage" | awk '{print $2}')
  ft=$(echo "$coverage" | awk '{print $4}')
  input=$(find "$artifacts" -type f | head -n 1)
  if [ "$status" = failed ]; then
    failed=1
    kind=$(grep -o -m 1 -E 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer): [a-z-]+|runtime error|vkloco fuzz finding' "$log" || true)
    status="failed (${kind:-see $log})"
  fi
  printf '%-13s %12s %9s %7s %7s %s\n' "$target" "${executions:-?}" "${exec_per_s:-?}" "${cov:-?}" "${ft:-?}" "$status"
  [ -z "$input" ] || echo "  input: $input (log: $log)"
  echo "$target,$seconds,${executions:-},${exec_per_s:-},${cov:-},${ft:-},${added:-},${rss:-},\"$status\",$input" >>"$csv"
  json_rows+=("{\"target\":\"$target\",\"seconds\":$seconds,\"executions\":${executions:-null},\"exec_per_s\":${exec_per_s:-null},\"cov\":${cov:-null},\"ft\":${ft:-null},\"corpus_added\":${added:-null},\"peak_rss_mb\":${rss:-null},\"status\":\"$status\",\"input\":\"$input\"}")
done
{
  echo "["
  for ((i = 0; i < ${#json_rows[@]}; ++i)); do
    printf '  %s%s\n' "${json_rows[$i]}" "$([ $i -lt $((${#json_rows[@]} - 1)) ] && echo ,)"
  done
  echo "]"
} >"$out/summary.json"
echo "summary: $out/summary.json, $out/summary.csv"
exit $failed
