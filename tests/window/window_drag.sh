#!/usr/bin/env bash
# Window input test under Xvfb, with real X input events sent by xdotool (XTest):
#  1. At rest, the window's S screenshot is the default `gltf-preview render` of the same
#     scene, camera and size, byte for byte (the full-quality frame, --ssaa 2).
#  2. A quick drag: left press, 100 pixels of motion and release, all queued while the viewer
#     is stopped (SIGSTOP), so that one poll handles them together, as a flick within one
#     frame is. The camera must orbit: the screenshot differs from step 1.
#  3. R, then the same drag spread over ten steps with pauses: the same orbit as step 2.
# Usage: window_drag.sh XVFB_RUN VIEW CLI SOURCE_DIR OUT_DIR
set -u
if [[ "${1:-}" != --inner ]]; then
  xvfb=$1
  shift
  # xvfb-run -a picks a free display; a start race with another Xvfb is retried.
  mkdir -p "$(dirname "$4")"
  for _ in 1 2 3; do
    "$xvfb" -a -s "-screen 0 1280x1024x24" bash "$0" --inner "$@" 2> "$4.xvfb.err"
    rc=$?
    cat "$4.xvfb.err" >&2
    grep -q "Xvfb failed to start" "$4.xvfb.err" || exit $rc
  done
  exit $rc
fi
shift
view=$1 cli=$2 src=$3 out=$4
command -v xdotool > /dev/null || { echo "window_drag: xdotool not found (install the xdotool package)"; exit 1; }
pid=
fail() { echo "window_drag: $*"; cat "$out/view.err" 2>/dev/null; [[ -n $pid ]] && kill -CONT "$pid" && kill "$pid"; exit 1; }
rm -rf "$out" && mkdir -p "$out"
scene=$src/samples/worksheet/worksheet.gltf
opts=(--size 240x240)

# Bounded waits (not timed assertions): poll a condition up to 900 times.
await() {
  for _ in $(seq 1 900); do
    "$@" && return 0
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.2
  done
  return 1
}
shots=0
wrote() { (( $(grep -cF -- "wrote $out/shot.png" "$out/view.err") >= shots )); }
title_at_rest() { xdotool getwindowname "$wid" 2>/dev/null | grep -q "at rest: ssaa 2, msaa 0"; }
find_window() { wid=$(xdotool search --name '^gltf-preview - ' 2>/dev/null | head -n 1); [[ -n $wid ]]; }
stopped() { [[ $(cut -d' ' -f3 "/proc/$pid/stat") == T ]]; }
# S writes --screenshot FILE (after the picture has come to rest); each is renamed to NAME.png.
shot() {
  shots=$((shots + 1))
  xdotool key s
  await wrote || fail "no screenshot after S ($1)"
  mv "$out/shot.png" "$out/$1.png"
}

"$view" "$scene" "${opts[@]}" --screenshot "$out/shot.png" 2> "$out/view.err" &
pid=$!
await find_window || fail "the viewer's window did not appear"
await title_at_rest || fail "the title never said the picture is at rest: $(xdotool getwindowname "$wid")"
# The pointer into the window, left of the centre (the cursor-position event the drag starts from).
xdotool mousemove --window "$wid" 70 120
shot rest

"$cli" render "$scene" "${opts[@]}" -o "$out/headless.png" || fail "headless render failed"
"$cli" compare "$out/rest.png" "$out/headless.png" --tolerance 0,0 > "$out/rest.json" ||
  fail "the window at rest $out/rest.png is not the default render $out/headless.png: $(cat "$out/rest.json")"

# The quick drag: all of it arrives while the viewer is stopped, so one poll handles it.
kill -STOP "$pid"
await stopped || fail "the viewer did not stop"
xdotool mousedown 1 mousemove_relative -- 100 0 mouseup 1
kill -CONT "$pid"
shot quick
if "$cli" compare "$out/quick.png" "$out/rest.png" > /dev/null; then
  fail "a quick drag (press, 100 px, release in one poll) did not move the camera ($out/quick.png)"
fi

# R, then the slow drag from the same point.
xdotool key r mousemove --window "$wid" 70 120
xdotool mousedown 1
for _ in $(seq 1 10); do
  sleep 0.05
  xdotool mousemove_relative -- 10 0
done
sleep 0.05
xdotool mouseup 1
shot slow
"$cli" compare "$out/quick.png" "$out/slow.png" > "$out/slow.json" ||
  fail "the quick drag $out/quick.png did not orbit as far as the slow one $out/slow.png: $(cat "$out/slow.json")"

xdotool key q
for _ in $(seq 1 900); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
kill -0 "$pid" 2>/dev/null && fail "the viewer did not quit on Q"
wait "$pid" || fail "the viewer exited with $?"
echo "window_drag: ok"
