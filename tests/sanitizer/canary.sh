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
# The run's options with the log path moved here.
asan=$(sed 's/log_path=[^:]*/log_path='"${out//\//\\/}"'\/asan/' <<<"$ASAN_OPTIONS")
ubsan=$(sed 's/log_path=[^:]*/log_path='"${out//\//\\/}"'\/ubsan/' <<<"${UBSAN_OPTIONS:-}")
fail=0

ASAN_OPTIONS="$asan" UBSAN_OPTIONS="$ubsan" "$canary" leak
status=$?
# With both runtimes the one log path in use is UBSAN_OPTIONS', whichever report it is.
report=$(cat "$out"/asan.* "$out"/ubsan.* 2>/dev/null)
if [[ $status -eq 0 ]] || ! grep -q "LeakSanitizer: detected memory leaks" <<<"$report" ||
   ! grep -q "4242 byte(s) in 1 object(s)" <<<"$report" || ! grep -q "loseAllocation" <<<"$report"; then
  echo "canary.sh: the lost 4242-byte allocation was not reported (exit $status):"
  echo "$report" | head -40
  fail=1
else
  echo "canary.sh: leak reported (exit $status) with the project's function in its stack"
fi
if grep -q "Tracer caught" <<<"$report"; then echo "canary.sh: LeakSanitizer's tracer crashed"; fail=1; fi

rm -f "$out"/asan.* "$out"/ubsan.*
ASAN_OPTIONS="$asan" UBSAN_OPTIONS="$ubsan" "$canary" ubsan
status=$?
report=$(cat "$out"/ubsan.* "$out"/asan.* 2>/dev/null)
if [[ $status -eq 0 ]] || ! grep -q "signed integer overflow" <<<"$report"; then
  echo "canary.sh: the signed overflow was not reported (exit $status):"
  echo "$report" | head -20
  fail=1
else
  echo "canary.sh: signed overflow reported (exit $status)"
fi
exit $fail
