#!/bin/bash
# Regenerates the error-against-time report's data with one command: builds gp_sweep and
# gltf-preview, runs the sweep (tens of minutes on 2 llvmpipe cores), and writes
# docs/error-vs-time.csv, the docs/error-vs-time*.png plots and the table and machine line
# inside docs/error-vs-time.md (between its sweep markers). The prose of the report
# (conclusions) is written by hand from these numbers.
#
#   bench/run_sweep.sh [BUILD_DIR] [--quick]      (default BUILD_DIR: build)
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "$0")/common.sh"
build=${1:-$src/build}
quick=${2:-}
cmake -S "$src" -B "$build" >/dev/null
make -C "$build" -j2 gp_sweep gltf-preview
out="$build/sweep"
"$build/bench/gp_sweep" "$out" $quick 2>&1 | tee "$out.log"

docs="$src/docs"
mkdir -p "$docs"
cp "$out/error-vs-time.csv" "$docs/error-vs-time.csv"
gnuplot -e "dir='$out'; out='$docs'" "$src/bench/sweep_plot.gp"

# The machine the numbers came from.
renderer=$(sed -n 's/^sweep: //p' "$out.log" | head -1)
{
  echo "Machine: $(dated_machine "$renderer")."
  echo
  echo "Tessellation order (least squares of log RMSE on log triangles, meshes up to 5000 triangles):"
  echo
  sed 's/^/- /' "$out/tessellation-fit.txt"
  echo
  cat "$out/error-vs-time-table.md"
} > "$out/generated.md"

# Replace what lies between the markers of docs/error-vs-time.md.
put_generated "$docs/error-vs-time.md" sweep "$out/generated.md"
