#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (their own build folder) and runs each for a
# bounded time over its committed seeds (fuzz/seeds/HARNESS/) plus, for the container and
# loader harnesses, the small .gltf/.glb files of tests/data and, when installed,
# assimp-testmodels (those under 20 KB), for the image harness the images of
# tests/data/hostile, with the harness's dictionary (fuzz/dict/).
# Hostile inputs named *_slow_* (a finding whose time is spent inside a library, bounded
# only by --timeout) are left out, so that the 10 s per-input timeout keeps meaning a hang.
# Crashes land in $out/HARNESS/crashes/; turn each into a tests/data/hostile/ file, a fix
# and a test (docs/fuzzing.md). Any crash, leak or sanitizer report fails the script.
#   fuzz/run_fuzz.sh [SECONDS] [HARNESS...]     (default 600 s each; container loader image)
#   fuzz/run_fuzz.sh ci [HARNESS...]            (what CI runs: a fixed seed and a fixed number
#                                                of executions per harness, so that the run is
#                                                the same on every machine, however fast)
# A timed run explores with a fresh seed each time; its findings are committed, and the ci run
# then replays them with the rest of the corpus.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
shift || true
declare -A ci_runs=([container]=400000 [loader]=40000 [image]=20000)
harnesses=("$@")
(( ${#harnesses[@]} )) || harnesses=(container loader image)
build=${GP_FUZZ_BUILD:-$src/build-hostile/clang-fuzz}
mkdir -p "$(dirname "$build")"
out=${GP_FUZZ_OUT:-$build/run}
jobs=${GP_JOBS:-2}

CC=clang CXX=clang++ cmake -S "$src" -B "$build" -DGP_FUZZ=ON -DGP_BUILD_TESTS=OFF -DGP_BUILD_VIEWER=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
targets=()
for h in "${harnesses[@]}"; do targets+=(--target "gp_fuzz_$h"); done
cmake --build "$build" "${targets[@]}" --target gltf-preview-oiio gltf-preview-draco gltf-preview-webp -j "$jobs"

# HDR and EXR decode through the OpenImageIO module, as in the product.
export GP_OIIO_MODULE=$build/viewer/gltf-preview-oiio.so
# Draco and WebP through their modules, likewise (loader/module_open.h).
export GP_DRACO_MODULE=$build/viewer/gltf-preview-draco.so
export GP_WEBP_MODULE=$build/viewer/gltf-preview-webp.so
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export OPENIMAGEIO_THREADS=1
status=0
for h in "${harnesses[@]}"; do
  dir=$out/$h
  # The ci run starts from nothing but the committed and copied inputs: what an earlier run
  # added to the corpus would change what this one does.
  [[ "$seconds" == ci ]] && rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/crashes" "$dir/extra"
  case "$h" in
    image) dict=$src/fuzz/dict/image.dict
       # The hostile images of tests/data/hostile (earlier findings among them) as well.
       find "$src/tests/data/hostile" -type f -size -20k \( -name '*.png' -o -name '*.jpg' -o -name '*.hdr' -o -name '*.exr' -o -name '*.webp' \) \
         ! -name '*_slow_*' | while read -r f; do cp "$f" "$dir/extra/$(basename "$f")"; done ;;
    *) dict=$src/fuzz/dict/gltf.dict
       find "$src/tests/data" /usr/share/assimp/models/glTF2 -type f -size -20k \( -name '*.gltf' -o -name '*.glb' \) \
         ! -name '*_slow_*' \
         2>/dev/null | while read -r f; do cp "$f" "$dir/extra/$(echo "$f" | md5sum | cut -c1-8)-$(basename "$f")"; done ;;
  esac
  if [[ "$seconds" == ci ]]; then
    bound=(-seed=1 -runs="${ci_runs[$h]}")
    what="${ci_runs[$h]} executions from seed 1"
  else
    bound=(-max_total_time="$seconds")
    what="$seconds s"
  fi
  echo "run_fuzz.sh: $h: $(ls "$src/fuzz/seeds/$h" | wc -l) committed seeds, $(ls "$dir/extra" | wc -l) extra, $what"
  rc=0
  "$build/fuzz/gp_fuzz_$h" "$dir/corpus" "$src/fuzz/seeds/$h" "$dir/extra" -dict="$dict" -max_len=20480 \
    "${bound[@]}" -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$dir/crashes/" \
    -print_final_stats=1 > "$dir/log.txt" 2>&1 || rc=$?
  grep -E "^#[0-9]+ +(DONE|INITED)|stat::number_of_executed_units|stat::peak_rss|cov:" "$dir/log.txt" | tail -3 || true
  if (( rc != 0 )); then
    echo "run_fuzz.sh: $h FAILED (exit $rc); the report:" >&2
    grep -A30 -E "ERROR|runtime error|deadly signal|Timeout|out-of-memory" "$dir/log.txt" | head -60 >&2 || tail -40 "$dir/log.txt" >&2
    ls "$dir/crashes" >&2
    status=1
  fi
done
exit $status
