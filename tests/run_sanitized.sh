#!/usr/bin/env bash
# A second build with AddressSanitizer and UndefinedBehaviorSanitizer (GP_SANITIZE=ON)
# that runs the whole test suite; any sanitizer report fails it. LeakSanitizer's
# reports of what Mesa, LLVM and OpenImageIO keep at exit are suppressed by library
# in tests/lsan.supp, never the project's own code.
#   tests/run_sanitized.sh [extra ctest arguments]
# GP_ASAN_BUILD (default build-asan) and GP_JOBS (default 2) adjust it; GP_ASAN_TARGETS
# (default: all) builds only the named targets, for a quicker partial run together with
# a ctest filter, e.g. GP_ASAN_TARGETS="gp_hostile_tests gp_unit_tests" ... -R '^(hostile|unit)[.]'.
# The build uses clang: with GCC 12, UBSan's reports ignore log_path when ASan is linked
# too (GCC bug 94328) and go to stderr only, where a test that captures its child's stderr
# would hide them; clang writes them to the log folder below.
set -uo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${GP_ASAN_BUILD:-$src/build-asan}
jobs=${GP_JOBS:-2}
cxx=${GP_ASAN_CXX:-clang++} cc=${GP_ASAN_CC:-clang}
command -v "$cxx" >/dev/null || { echo "run_sanitized.sh: $cxx not found (apt-get install clang)"; exit 1; }
# A build folder configured with another compiler is made anew.
if [ -f "$build/CMakeCache.txt" ] &&
   ! grep -qx "CMAKE_CXX_COMPILER:[A-Z]*=$(command -v "$cxx")" "$build/CMakeCache.txt"; then
  rm -rf "$build"
fi
logs=$build/sanitizer-logs
start=$(date +%s)

# Reports go to files as well as stderr, so that a report inside a test that expects a
# failing exit code (the CLI tests) still fails the run below.
# intercept_tls_get_addr=0: GCC 12's (and LLVM 14's) __tls_get_addr interceptor takes a
# dynamic TLS block that starts 16 bytes past a 4 KiB boundary for a pre-2.25 glibc header
# and reads the two words before it as a range to scan; with glibc 2.36 the block is a
# plain heap block that sometimes lands there, and LeakSanitizer's tracer then faults at
# exit ("Tracer caught signal 11", no leak report; render.assets_ortho_camera hits it in
# this build, docs/limits.md). Without the interceptor LeakSanitizer does not scan dynamic
# TLS as roots; the project keeps nothing there (its one dlopen'ed module,
# gltf-preview-oiio.so, has no TLS segment), and tests/sanitizer/canary.sh checks that a
# leak of its own is still reported.
# GP_ASAN_LEAKS=0 turns LeakSanitizer off, for a quicker look.
export ASAN_OPTIONS="detect_leaks=${GP_ASAN_LEAKS:-1}:intercept_tls_get_addr=0:halt_on_error=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1:detect_odr_violation=0:log_path=$logs/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan"
export LSAN_OPTIONS="suppressions=$src/tests/lsan.supp:print_suppressions=0"
# Function names in the reports (the canary test looks for one).
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ]; then
  for s in "$(command -v llvm-symbolizer)" /usr/lib/llvm-14/bin/llvm-symbolizer; do
    if [ -x "$s" ]; then export ASAN_SYMBOLIZER_PATH=$s; break; fi
  done
fi

cmake -S "$src" -B "$build" -DGP_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" || exit 1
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
