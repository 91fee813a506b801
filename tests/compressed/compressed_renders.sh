#!/usr/bin/env bash
# Compressed assets made at test time by the real tools (gltfpack -cc for
# EXT_meshopt_compression, draco_transcoder for KHR_draco_mesh_compression, cwebp for
# EXT_texture_webp) from the project's own assets; each renders within its stated tolerance
# of its uncompressed source (docs/limits.md gives the measured values), and `info` names
# the extension with compressed and decoded sizes.
#   compressed_renders.sh GLTF_PREVIEW OUT_DIR
set -euo pipefail
cli=$1
out=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$out" && mkdir -p "$out"
for tool in gltfpack draco_transcoder cwebp; do
  command -v $tool >/dev/null || { echo "FAIL: $tool is missing (./setup.sh test installs it)"; exit 1; }
done
failures=0

# Both renders with the same environment, camera and tangent frame (the tools drop
# EXT_lights_image_based, the camera node's use and the material's extras).
render() { "$cli" render "$1" --env "$out/ws" --tangent-frame uv --camera auto --size 256 -o "$2"; }

# check NAME SOURCE COMPRESSED MAX_RMSE: renders both and compares their RGB.
check() {
  local name=$1 a=$2 b=$3 max=$4
  render "$a" "$out/$name.source.png"
  render "$b" "$out/$name.png"
  local rmse
  rmse=$("$cli" compare "$out/$name.source.png" "$out/$name.png" | python3 -c 'import json,sys; print(json.load(sys.stdin)["rmse"])' || true)
  if python3 -c "import sys; sys.exit(0 if float('$rmse') <= $max else 1)"; then
    echo "ok   $name: rmse $rmse <= $max"
  else
    echo "FAIL $name: rmse $rmse > $max"
    failures=$((failures + 1))
  fi
}

# check_info FILE EXTENSION: `info` lists the extension and a decoded object of it.
check_info() {
  if "$cli" info "$1" | python3 -c '
import json, sys
j = json.load(sys.stdin)
ext = sys.argv[1]
assert ext in j["extensions_used"], j["extensions_used"]
objs = [c for c in j["compressed"] if c["extension"] == ext]
assert objs and all(c["compressed_bytes"] > 0 and c["decoded_bytes"] > 0 for c in objs), j["compressed"]
print("ok   info %s: %d objects, %d bytes in the file, %d decoded" % (ext, len(objs),
      sum(c["compressed_bytes"] for c in objs), sum(c["decoded_bytes"] for c in objs)))' "$2"; then :
  else
    echo "FAIL info $1 ($2)"
    failures=$((failures + 1))
  fi
}

cp -r "$src/samples/worksheet" "$out/ws"
cp "$src/tests/data/builtin/sphere.gltf" "$src/tests/data/builtin/sphere.bin" "$out/"
ws=$out/ws/worksheet.gltf

# EXT_meshopt_compression. Without quantisation (-noq) the codec is lossless: the render
# matches but for the reordered triangles' rasterisation. With gltfpack's default
# quantisation (14-bit positions, 8-bit normals, 12-bit texcoords) vertices move slightly.
gltfpack -i "$ws" -o "$out/ws/ws_meshopt_noq.gltf" -cc -noq >/dev/null
gltfpack -i "$ws" -o "$out/ws/ws_meshopt.gltf" -cc >/dev/null
gltfpack -i "$out/sphere.gltf" -o "$out/sphere_meshopt.glb" -cc >/dev/null
check meshopt_noq "$ws" "$out/ws/ws_meshopt_noq.gltf" 0.002
check meshopt_worksheet "$ws" "$out/ws/ws_meshopt.gltf" 0.04
check meshopt_sphere "$out/sphere.gltf" "$out/sphere_meshopt.glb" 0.05
check_info "$out/sphere_meshopt.glb" EXT_meshopt_compression

# KHR_draco_mesh_compression: the defaults (11-bit positions, 10-bit texcoords, 8-bit
# normals), and 30 bits each, where the decode is all but exact.
draco_transcoder -i "$ws" -o "$out/ws/ws_draco.gltf" >/dev/null
draco_transcoder -i "$ws" -o "$out/ws/ws_draco_fine.gltf" -qp 30 -qt 30 -qn 30 >/dev/null
draco_transcoder -i "$out/sphere.gltf" -o "$out/sphere_draco.glb" >/dev/null
check draco_fine "$ws" "$out/ws/ws_draco_fine.gltf" 0.002
check draco_worksheet "$ws" "$out/ws/ws_draco.gltf" 0.06
check draco_sphere "$out/sphere.gltf" "$out/sphere_draco.glb" 0.05
check_info "$out/sphere_draco.glb" KHR_draco_mesh_compression

# EXT_texture_webp: lossless (the same pixels) and lossy at quality 90, with the PNG as
# fallback, and lossy with the extension required and no fallback.
cwebp -quiet -lossless "$out/ws/normal_scales.png" -o "$out/ws/normal_scales.webp"
python3 "$src/tests/compressed/add_webp.py" "$ws" "$out/ws/ws_webp_lossless.gltf"
check webp_lossless "$ws" "$out/ws/ws_webp_lossless.gltf" 0.0
cwebp -quiet -q 90 "$out/ws/normal_scales.png" -o "$out/ws/normal_scales.webp"
python3 "$src/tests/compressed/add_webp.py" "$ws" "$out/ws/ws_webp.gltf"
python3 "$src/tests/compressed/add_webp.py" "$ws" "$out/ws/ws_webp_required.gltf" --required
check webp_q90 "$ws" "$out/ws/ws_webp.gltf" 0.075
check webp_q90_required "$ws" "$out/ws/ws_webp_required.gltf" 0.075
check_info "$out/ws/ws_webp_required.gltf" EXT_texture_webp

# Both at once: gltfpack's meshopt geometry, then WebP textures added to it (gltfpack 0.18
# does not carry EXT_texture_webp through).
python3 "$src/tests/compressed/add_webp.py" "$out/ws/ws_meshopt.gltf" "$out/ws/ws_meshopt_webp.gltf" --required
check meshopt_and_webp "$ws" "$out/ws/ws_meshopt_webp.gltf" 0.08

if (( failures )); then
  echo "$failures compressed render check(s) failed; images in $out"
  exit 1
fi
