#!/usr/bin/env bash
# The window's frame time while the camera moves (docs/performance.md, not a test): the
# window at 1280 x 720 under Xvfb, one sample per pixel while moving (the window's rule), and
# a left drag sent by xdotool (XTest) for as long as it runs, so that every measured frame is
# drawn from a new camera. --frames ends the run; --timings gives the median, min and max
# frame time and the draw / blit / swap medians.
#   bench/viewer_moving_bench.sh VIEW_EXE SOURCE_DIR [FRAMES] [RUNS]
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
if [[ "${1:-}" != --inner ]]; then
  echo "machine: $(machine)"
  echo "load average before: $(load_average)"
  xvfb-run -a -s "-screen 0 1920x1080x24" bash "$0" --inner "$@"
  echo "load average after: $(load_average)"
  exit
fi
shift
view=$1 src=$2 frames=${3:-200} runs=${4:-3}
command -v xdotool > /dev/null || { echo "xdotool not found"; exit 1; }
echo "size: 1280x720, frames: $frames, part 4 (the default), dragged (orbit) all along, $runs runs"
for scene in worksheet/worksheet.gltf nissibeach/nissibeach.gltf; do
  for ((r = 0; r < runs; r++)); do
    log=$(mktemp)
    "$view" "$src/samples/$scene" --size 1280x720 --frames $((frames + 10)) --timings -q 2> "$log" &
    pid=$!
    wid=
    for _ in $(seq 1 300); do
      wid=$(xdotool search --name '^gltf-preview - ' 2>/dev/null | head -n 1) && [[ -n $wid ]] && break
      sleep 0.05
    done
    [[ -n $wid ]] || { echo "no window"; cat "$log"; exit 1; }
    xdotool mousemove --window "$wid" 300 360 mousedown 1
    # Back and forth, 8 pixels every 10 ms, from one xdotool process (one per step would
    # take a good share of these two cores), until the window has drawn its frames.
    steps=()
    for ((k = 0; k < 3000; k++)); do
      ((k / 60 % 2 == 0)) && steps+=(mousemove_relative -- 8 0 sleep 0.01) || steps+=(mousemove_relative -- -8 0 sleep 0.01)
    done
    xdotool "${steps[@]}" 2>/dev/null &
    mover=$!
    while kill -0 "$pid" 2>/dev/null; do sleep 0.05; done
    kill "$mover" 2>/dev/null || true
    wait "$mover" 2>/dev/null || true
    xdotool mouseup 1 2>/dev/null || true
    wait "$pid" || true
    echo "$(basename "$scene" .gltf) run $((r + 1)): $(grep frame_ms_median "$log")"
    rm -f "$log"
  done
done
