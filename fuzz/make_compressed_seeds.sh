#!/usr/bin/env bash
# The compressed seeds (committed; each under 20 KB), made by the real tools from the
# project's small assets: gltfpack -cc (EXT_meshopt_compression, with KHR_mesh_quantization
# and the OCTAHEDRAL filter), draco_transcoder (KHR_draco_mesh_compression) and cwebp
# (EXT_texture_webp), into fuzz/seeds/loader/ and, for the WebP images, fuzz/seeds/image/.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
loader=$src/fuzz/seeds/loader
image=$src/fuzz/seeds/image
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for a in double_sided texcoord1 quad_modes; do
  gltfpack -i "$src/tests/data/assets/$a.gltf" -o "$loader/meshopt_$a.glb" -cc >/dev/null
done
# draco_transcoder 1.5.5 refuses the small assets' data: URI textures; these two it takes.
draco_transcoder -i "$src/tests/data/assets/double_sided.gltf" -o "$loader/draco_double_sided.glb" >/dev/null
draco_transcoder -i "$src/tests/data/builtin/sphere.gltf" -o "$loader/draco_sphere.glb" -qp 8 -qt 6 -qn 6 >/dev/null
# INDICES mode (gltfpack writes strips' and fans' indices as sequences) and no quantisation.
gltfpack -i "$src/tests/data/assets/quad_modes.gltf" -o "$loader/meshopt_noq_quad_modes.glb" -cc -noq >/dev/null
cwebp -quiet -lossless "$src/tests/data/compressed/checker.png" -o "$image/checker_lossless.webp"
cwebp -quiet -q 60 "$src/tests/data/compressed/checker.png" -o "$image/checker_lossy.webp"
cwebp -quiet -q 80 -alpha_q 50 "$src/tests/data/compressed/checker.png" -o "$image/checker_alpha.webp" 2>/dev/null || true
# A WebP texture embedded in the glTF (the loader harness reads one file).
python3 - "$src" "$loader" <<'PY'
import base64, json, sys
src, loader = sys.argv[1], sys.argv[2]
d = json.load(open(src + "/tests/data/compressed/checker_webp.gltf"))
for img in d["images"]:
    data = open(src + "/tests/data/compressed/" + img["uri"], "rb").read()
    img["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    img["mimeType"] = "image/webp" if img["uri"] and data[8:12] == b"WEBP" else "image/png"
json.dump(d, open(loader + "/webp_texture.gltf", "w"), separators=(",", ":"))
PY
ls -la "$loader"/meshopt_* "$loader"/draco_* "$loader"/webp_* "$image"/*.webp
