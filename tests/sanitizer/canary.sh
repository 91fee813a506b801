#!/usr/bin/env bash
# Checks that the sanitizer run would catch what it is there for: the canary's lost
# allocation must come out as a LeakSanitizer report naming the project's function (so
# tests/lsan.supp hides none of the project's code, and LeakSanitizer works in a process
# with llvmpipe's threads under the run's options), and its signed overflow as a UBSan
# report. The reports go to a folder of this test's own, not to the run's log folder.
#   canary.sh CANARY_BINARY OUT_DIR
set -uo pipefail
canary="$1" out="$2"
rm -rf "$out" && mkdir -p "$out"
: "${ASAN_OPTIONS:?run this under tests/run_sanitized.sh}"
# The run's options with the log path moved here (a later flag overrides an earlier one).
asan="$ASAN_OPTIONS:log_path=$out/asan"
ubsan="${UBSAN_OPTIONS:-}:log_path=$out/ubsan"
fail=0

# expect MODE WHAT PATTERN...: the canary run in MODE must fail and leave a report that
# holds every PATTERN, and no tracer crash.
expect() {
  local mode=$1 what=$2 status report ok=1 p
  shift 2
  rm -f "$out"/asan.* "$out"/ubsan.*
  ASAN_OPTIONS="$asan" UBSAN_OPTIONS="$ubsan" "$canary" "$mode"
  status=$?
  # With both runtimes the one log path in use is UBSAN_OPTIONS', whichever report it is.
  report=$(cat "$out"/asan.* "$out"/ubsan.* 2>/dev/null)
  [[ $status -ne 0 ]] || ok=0
  for p in "$@"; do grep -qF "$p" <<<"$report" || ok=0; done
  if grep -q "Tracer caught" <<<"$report"; then echo "canary.sh: LeakSanitizer's tracer crashed"; ok=0; fi
  if (( ok )); then
    echo "canary.sh: $what reported (exit $status)"
  else
    echo "canary.sh: $what not reported (exit $status):"
    echo "$report" | head -40
    fail=1
  fi
}

expect leak "the lost 4242-byte allocation (its stack naming loseAllocation)" \
  "LeakSanitizer: detected memory leaks" "4242 byte(s) in 1 object(s)" "loseAllocation"
expect ubsan "the signed overflow" "signed integer overflow"
exit $fail
