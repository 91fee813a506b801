#!/usr/bin/env bash
# What the worker's sandbox (docs/limits.md) costs per file: one supervised worker per file
# (--timeout) with --sandbox on and with --sandbox off, alternating, on a thumbnail-sized
# render. Wall time of the whole process, and the sandbox's own set-up inside the worker
# (the "sandbox" stage of --timings: both Landlock stages and the seccomp filter).
#   bench/sandbox_bench.sh [BUILD_DIR]      (RUNS=N, default 21)
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
build="${1:-$src/build}"
cli="$build/viewer/gltf-preview"
runs="${RUNS:-21}"
bench_tmp
echo "machine: $(machine), kernel $(uname -r)"
echo

declare -A wall setup
scenes=(tests/data/builtin/sphere.gltf samples/nissibeach/nissibeach.gltf)
for scene in "${scenes[@]}"; do
  for ((i = 0; i < runs; i++)); do
    for m in on off; do
      s=$(now)
      "$cli" render "$src/$scene" --size 256 --timeout 60 --sandbox $m --timings -o "$tmp/a.png" 2>"$tmp/err"
      wall[$scene.$m]+="$(echo "$(now) - $s" | bc) "
      # The worker's line comes first; the supervisor's own (no sandbox there) follows.
      setup[$scene.$m]+="$(grep -o '"sandbox": [0-9.e+-]*' "$tmp/err" | head -1 | awk '{print $2}') "
    done
  done
done
echo "## Per file ($runs runs each, alternating on/off, 256x256, one worker per file)"
echo "| scene | --sandbox | wall s, median (min..max) | sandbox set-up ms, median (min..max) |"
echo "|---|---|---|---|"
for scene in "${scenes[@]}"; do
  for m in on off; do
    echo "| $scene | $m | $(stats ${wall[$scene.$m]}) | $(stats ${setup[$scene.$m]}) |"
  done
done
