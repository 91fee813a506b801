#!/usr/bin/env bash
# A second build with AddressSanitizer and UndefinedBehaviorSanitizer (GP_SANITIZE=ON)
# that runs the whole test suite; any sanitizer report fails it. LeakSanitizer's
# reports of what Mesa, LLVM and OpenImageIO keep at exit are suppressed by library
# in tests/lsan.supp, never the project's own code.
#   tests/run_sanitized.sh [extra ctest arguments]
# GP_ASAN_BUILD (default build-asan) and GP_JOBS (default 2) adjust it; GP_ASAN_TARGETS
# (default: all) builds only the named targets, for a quicker partial run together with
# a ctest filter, e.g. GP_ASAN_TARGETS="gp_hostile_tests gp_unit_tests" ... -R '^(hostile|unit)[.]'.
set -uo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${GP_ASAN_BUILD:-$src/build-asan}
jobs=${GP_JOBS:-2}
logs=$build/sanitizer-logs
start=$(date +%s)

# Reports go to files as well as stderr, so that a report inside a test that expects a
# failing exit code (the CLI tests) still fails the run below.
# GP_ASAN_LEAKS=0 turns LeakSanitizer off (CI does: its tracer crashes now and then on
# llvmpipe's threads at exit, "Tracer caught signal 11"); run by hand, leaks are checked.
export ASAN_OPTIONS="detect_leaks=${GP_ASAN_LEAKS:-1}:halt_on_error=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1:detect_odr_violation=0:log_path=$logs/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan"
export LSAN_OPTIONS="suppressions=$src/tests/lsan.supp:print_suppressions=0"

cmake -S "$src" -B "$build" -DGP_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo || exit 1
# The build runs test binaries (gtest discovery), so the options hold for it too.
rm -rf "$logs" && mkdir -p "$logs"
if [ -n "${GP_ASAN_TARGETS:-}" ]; then
  # shellcheck disable=SC2086
  cmake --build "$build" -j "$jobs" --target $GP_ASAN_TARGETS || exit 1
else
  cmake --build "$build" -j "$jobs" || exit 1
fi
built=$(date +%s)
rm -rf "$logs" && mkdir -p "$logs"
(cd "$build" && ctest --output-on-failure -j "$jobs" "$@")
status=$?
end=$(date +%s)
reports=$(find "$logs" -type f | sort)
if [ -n "$reports" ]; then
  echo "run_sanitized.sh: sanitizer reports (not allowed):"
  for r in $reports; do echo "== $r"; head -60 "$r"; done
  status=1
fi
echo "run_sanitized.sh: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s; status $status"
exit $status
