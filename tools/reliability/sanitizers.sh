#!/usr/bin/env bash
# The whole ctest suite under AddressSanitizer + UndefinedBehaviorSanitizer (issue 12,
# item 2), outside CI: its cold build and its run take longer than CI's 30 minutes on 2
# cores (README, "Reliability"). tools/reliability/sanitizers.sh [OUT] [CTEST ARGS...]
#   1. builds the `asan` preset (GCC, -O1, ASan + UBSan, UBSan's first finding aborts);
#   2. runs `ctest --preset asan` (every test, the validation layer on as in CI, the GPU
#      tests on lavapipe; the programs the CLI tests start are the ASan builds too), with
#      LeakSanitizer on and tools/reliability/lsan.supp naming the leaks that are not
#      vkloco's (the preset sets the sanitizers' options);
#   3. scans every test's output for sanitizer reports, so a finding in a child process
#      whose exit status a test ignored still counts;
#   4. writes OUT/summary.json (tests, failed, findings, build and test seconds) and
#      OUT/ctest.log, OUT/findings.txt.
# Exits 1 when a test failed or a sanitizer reported anything. OUT defaults to
# build/asan-runs/<UTC time>. Environment: VKLOCO_ASAN_JOBS build jobs (ninja's default).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=$(realpath -m "${1:-build/asan-runs/$(date -u +%Y%m%dT%H%M%SZ)}")
shift || true
mkdir -p "$out"

start=$(date +%s)
commit=$(git rev-parse --short HEAD)
[ -f build/asan/build.ninja ] || cmake --preset asan >"$out/configure.log"
cmake --build --preset asan ${VKLOCO_ASAN_JOBS:+-j "$VKLOCO_ASAN_JOBS"} >"$out/build.log" 2>&1 ||
  { tail -n 40 "$out/build.log" >&2; echo "sanitizers.sh: the asan build failed: $out/build.log" >&2; exit 1; }
built=$(date +%s)

# The preset sets ASAN_OPTIONS, LSAN_OPTIONS (with the suppressions) and UBSAN_OPTIONS.
status=0
ctest --preset asan "$@" >"$out/ctest.txt" 2>&1 || status=1
tested=$(date +%s)
# ctest keeps every test's whole output there, passed tests' too.
cp build/asan/Testing/Temporary/LastTest.log "$out/ctest.log"

# The reports' first lines: ASan's "ERROR: AddressSanitizer: ...", LSan's "ERROR:
# LeakSanitizer: ...", UBSan's "file:line:col: runtime error: ...".
grep -E 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:' "$out/ctest.log" >"$out/findings.txt" || true
findings=$(wc -l <"$out/findings.txt")
[ "$findings" -eq 0 ] || status=1

summary=$(grep -E '^[0-9]+% tests passed' "$out/ctest.txt" | tail -n 1)
tests=$(echo "$summary" | sed -E 's/.* out of ([0-9]+)$/\1/')
failed=$(echo "$summary" | sed -E 's/.*, ([0-9]+) tests failed.*/\1/')
cat >"$out/summary.json" <<EOF
{"preset": "asan", "commit": "$commit", "tests": ${tests:-null}, "failed": ${failed:-null},
 "sanitizer_findings": $findings, "build_s": $((built - start)), "test_s": $((tested - built))}
EOF
echo "sanitizers: ${summary:-no ctest summary, see $out/ctest.txt}; $findings sanitizer findings; build $((built - start)) s, tests $((tested - built)) s"
[ "$findings" -eq 0 ] || { echo "findings (first lines; whole reports in $out/ctest.log):" >&2; head -n 20 "$out/findings.txt" >&2; }
grep -A 1000 'The following tests FAILED' "$out/ctest.txt" >&2 || true
echo "summary: $out/summary.json"
exit $status
