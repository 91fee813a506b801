#!/usr/bin/env bash
# Builds the loader's libFuzzer harness with clang (its own build folder) and runs it for a
# bounded time, seeded with the samples, the test data, the hostile corpus and, when
# installed, assimp-testmodels' glTF 2 files. Crashes land in $out/crashes/; turn each
# into a tests/data/hostile/ file and a fix (docs/fuzzing.md).
#   fuzz/run_fuzz.sh [SECONDS]        (default 600)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
build=${GP_FUZZ_BUILD:-$src/build-hostile/clang-fuzz}
out=${GP_FUZZ_OUT:-$build/run}
jobs=${GP_JOBS:-2}

CC=clang CXX=clang++ cmake -S "$src" -B "$build" -DGP_FUZZ=ON -DGP_BUILD_TESTS=OFF -DGP_BUILD_VIEWER=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target gp_fuzz_loader -j "$jobs"

mkdir -p "$out/corpus" "$out/crashes" "$out/seeds"
find "$src/samples" "$src/tests/data" /usr/share/assimp/models/glTF2 -type f \( -name '*.gltf' -o -name '*.glb' \) \
  2>/dev/null | while read -r f; do cp "$f" "$out/seeds/$(echo "$f" | md5sum | cut -c1-12)$(basename "$f")"; done
largest=$(find "$out/seeds" -type f -printf '%s\n' | sort -n | tail -1)
max_len=$((largest + 4096))
echo "run_fuzz.sh: $(ls "$out/seeds" | wc -l) seeds, largest $largest bytes, -max_len=$max_len, $seconds s"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
"$build/fuzz/gp_fuzz_loader" "$out/corpus" "$out/seeds" -max_len="$max_len" -max_total_time="$seconds" \
  -timeout=20 -rss_limit_mb=4096 -artifact_prefix="$out/crashes/" -print_final_stats=1 || status=$?
echo "run_fuzz.sh: exit $status; crashes: $(ls "$out/crashes" | wc -l) in $out/crashes"
exit $status
