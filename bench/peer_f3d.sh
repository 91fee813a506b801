#!/usr/bin/env bash
# Peer comparison: the same sample at 512x512 rendered to PNG by f3d (Debian package f3d,
# under xvfb-run when there is no display, with an equirectangular version of the sample's
# environment as its HDRI) and by gltf-preview, alternating runs in one session. Prints each
# tool's wall time (median, min..max) and the ratio.
#   bench/peer_f3d.sh [BUILD_DIR] [RUNS] [BEFORE_CLI]
# BEFORE_CLI: a second gltf-preview (the build before a change), run in the same rounds after
# f3d and before BUILD_DIR's, with its own line and ratio.
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
build="${1:-$src/build}"
runs="${2:-11}"
command -v f3d >/dev/null || { echo "f3d is not installed (apt-get install f3d)"; exit 1; }
bench_tmp
scene="$src/samples/nissibeach/nissibeach.gltf"
"$build/bench/equirect_export" "$scene" "$tmp/nissibeach_equirect.png" 1024
run_f3d=(f3d "$scene" --output "$tmp/f3d.png" --resolution 512,512 --hdri "$tmp/nissibeach_equirect.png" -q)
[[ -n "${DISPLAY:-}" ]] || run_f3d=(xvfb-run -a -s "-screen 0 1024x768x24" "${run_f3d[@]}")
run_gp=("$build/viewer/gltf-preview" render "$scene" --size 512 -o "$tmp/gp.png")
before="${3:-}"
run_before=("$before" render "$scene" --size 512 -o "$tmp/before.png")
"${run_f3d[@]}" >/dev/null 2>&1 || { echo "f3d failed to render"; exit 1; }
tf="" tg="" tb=""
for ((i = 0; i < runs; i++)); do
  s=$(now); "${run_f3d[@]}" >/dev/null 2>&1; tf+="$(echo "$(now) - $s" | bc) "
  sleep 1  # what the other tool left running (xvfb-run stopping its X server) ends first
  if [[ -n "$before" ]]; then
    s=$(now); "${run_before[@]}" 2>/dev/null; tb+="$(echo "$(now) - $s" | bc) "
    sleep 1
  fi
  s=$(now); "${run_gp[@]}" 2>/dev/null; tg+="$(echo "$(now) - $s" | bc) "
  sleep 1
done
echo "machine: $(machine)"
echo "scene: samples/nissibeach/nissibeach.gltf at 512x512, $runs alternating runs"
# shellcheck disable=SC2086
xvfb=yes; [[ -n "${DISPLAY:-}" ]] && xvfb="no, DISPLAY $DISPLAY"
echo "f3d $(f3d --version 2>&1 | head -1 | awk '{print $2}') (xvfb-run per run: $xvfb): $(stats $tf) s"
if [[ -n "$before" ]]; then
  # shellcheck disable=SC2086
  echo "gltf-preview before ($before): $(stats $tb) s, ratio f3d / it $(printf '%.2f' "$(echo "$(median $tf) / $(median $tb)" | bc -l)")"
fi
# shellcheck disable=SC2086
echo "gltf-preview: $(stats $tg) s"
# shellcheck disable=SC2086
echo "ratio f3d / gltf-preview (medians): $(printf '%.2f' "$(echo "$(median $tf) / $(median $tg)" | bc -l)")"
cp "$tmp/f3d.png" "${PEER_OUT:-/tmp}/peer_f3d.png" 2>/dev/null || true
cp "$tmp/gp.png" "${PEER_OUT:-/tmp}/peer_gltf_preview.png" 2>/dev/null || true
