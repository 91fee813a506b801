#!/usr/bin/env bash
# Viewer frame time vs the headless offscreen path, per sample, at 1280x720 (not a test).
# Usage: viewer_bench.sh VIEW_EXE HEADLESS_BENCH_EXE SOURCE_DIR [FRAMES]
# The window runs under Xvfb with vsync off (--frames turns it off); both report the median,
# min and max frame time in ms over FRAMES frames after warm-up frames.
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
view=$1 headless=$2 src=$3 frames=${4:-150}
size=1280x720
echo "machine: $(machine)"
echo "size: $size, frames: $frames, part 4 (the default), the scene's default camera"
echo "load average before: $(load_average)"
for scene in worksheet/worksheet.gltf nissibeach/nissibeach.gltf; do
  name=$(basename "$scene" .gltf)
  # +10 frames: the window drops its first 10 intervals as warm-up.
  window=$(xvfb-run -a -s "-screen 0 1920x1080x24" "$view" "$src/samples/$scene" --size $size \
             --frames $((frames + 10)) --timings -q 2>&1 >/dev/null | grep frame_ms_median)
  offscreen=$("$headless" "$src/samples/$scene" $size "$frames")
  echo "$name window (GLFW/Xvfb, blit + swap): $window"
  echo "$name headless (OSMesa FBO + glFinish): $offscreen"
done
echo "load average after: $(load_average)"
