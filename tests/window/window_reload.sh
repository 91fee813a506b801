#!/usr/bin/env bash
# Window reload test: the viewer watches a copy of the worksheet sample; a broken save must
# leave the window open, a good save by rename (new baseColorFactor) must reload the scene
# and keep the camera the person chose (C: the auto camera). The screenshot after the reload
# must match the headless render of the new file through that camera.
# Usage: window_reload.sh XVFB_RUN VIEW CLI SOURCE_DIR OUT_DIR
set -u
xvfb=$1 view=$2 cli=$3 src=$4 out=$5
fail() { echo "window_reload: $*"; cat "$out/view.err" 2>/dev/null; kill "$pid" 2>/dev/null; exit 1; }
rm -rf "$out" && mkdir -p "$out/scene" && cp "$src"/samples/worksheet/* "$out/scene/"
scene=$out/scene/worksheet.gltf
opts=(--size 256x192 --part 3)

"$xvfb" -a -s "-screen 0 1280x1024x24" "$view" "$scene" "${opts[@]}" --keys C --until-reloads 1 \
  --screenshot "$out/window.png" -v 2> "$out/view.err" &
pid=$!
# Waits (bounded, not timed) for a line on the viewer's stderr.
await() {
  for _ in $(seq 1 900); do
    grep -qF -- "$1" "$out/view.err" && return 0
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.2
  done
  return 1
}
await "watching" || fail "the viewer did not start watching its files"

# A broken save (editors write a new file and rename it over the old one).
printf '{ broken' > "$out/scene/.worksheet.gltf.tmp" && mv "$out/scene/.worksheet.gltf.tmp" "$scene"
# The loader's message names the file: "gltf-preview-view: SCENE: ...".
await "$scene: " || fail "no load error reported for the broken file"
kill -0 "$pid" 2>/dev/null || fail "the window closed on a load error"

# A good save: the sample with a red-tinted mirror.
sed 's/"baseColorFactor": \[1.0, 1.0, 1.0, 1.0\]/"baseColorFactor": [1.0, 0.3, 0.3, 1.0]/' \
  "$src/samples/worksheet/worksheet.gltf" > "$out/scene/.worksheet.gltf.tmp"
grep -q '0.3, 0.3' "$out/scene/.worksheet.gltf.tmp" || fail "could not edit the sample"
mv "$out/scene/.worksheet.gltf.tmp" "$scene"
for _ in $(seq 1 900); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
kill -0 "$pid" 2>/dev/null && fail "the viewer did not finish after the reload"
wait "$pid" || fail "the viewer exited with $?"
grep -q "reloaded" "$out/view.err" || fail "no reload reported"

"$cli" render "$scene" "${opts[@]}" --camera auto -o "$out/headless.png" || fail "headless render failed"
"$cli" render "$src/samples/worksheet/worksheet.gltf" "${opts[@]}" --camera auto -o "$out/before.png" || fail "headless render failed"
"$cli" compare "$out/window.png" "$out/headless.png" > /dev/null ||
  fail "the reloaded window $out/window.png differs from $out/headless.png"
# The edit must show: the old file's picture is not a match.
if "$cli" compare "$out/window.png" "$out/before.png" > /dev/null; then
  fail "the window still shows the scene from before the save"
fi
echo "window_reload: ok"
