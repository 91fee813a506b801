#!/bin/bash
# The ground truth of --shading pbr (docs/error-vs-time.md): builds gp_pbr_sweep, runs it
# (a few minutes on 2 cores: ten 160 x 160 truths at --ssaa 3 --spp 256, then 16 prefilter
# configurations x 10 GL renders, the prefilter timed 3 times each in alternating rounds),
# draws docs/error-vs-time-pbr.png, copies the side-by-side docs/pbr_truth.png, and writes
# the generated tables and the machine line between the pbr markers of docs/error-vs-time.md.
#
#   bench/pbr_sweep.sh [BUILD_DIR]      (default BUILD_DIR: build)
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "$0")/common.sh"
build=${1:-$src/build}
cmake -S "$src" -B "$build" >/dev/null
make -C "$build" -j2 gp_pbr_sweep
out="$build/pbr-sweep"
mkdir -p "$out"
"$build/bench/gp_pbr_sweep" "$out" 2>&1 | tee "$out.log"

docs="$src/docs"
gnuplot -e "dir='$out'; out='$docs'" "$src/bench/pbr_sweep_plot.gp"
cp "$out/pbr-truth.png" "$docs/pbr_truth.png"

renderer=$(sed -n 's/^renderer: //p' "$out.log" | head -1)
{
  echo "Machine: $(dated_machine "$renderer")."
  echo
  echo "Per sphere, default knobs (8-bit sRGB levels unless marked linear):"
  echo
  cat "$out/pbr-spheres.md"
  echo
  echo "The knobs, one at a time around the defaults (face 128, 6 levels, 64 samples); error = mean over the ten spheres:"
  echo
  cat "$out/pbr-knobs.md"
  echo
  echo "The irradiance alone (linear radiance units, the studio light, cube frame):"
  echo
  cat "$out/pbr-sh9.md"
} > "$out/generated.md"

put_generated "$docs/error-vs-time.md" pbr-sweep "$out/generated.md"
