#!/usr/bin/env bash
# Remakes the small compressed files the unit tests read (so that they need no tool), from
# the project's own assets: gltfpack (0.18) for EXT_meshopt_compression, draco_transcoder
# (1.5.5) for KHR_draco_mesh_compression, cwebp for EXT_texture_webp. The KHR_texture_basisu
# files hold a KTX2 signature only (no Debian package makes or decodes KTX2): the tool
# never decodes them.
set -euo pipefail
cd "$(dirname "$0")"
data=..
gltfpack -i $data/builtin/sphere.gltf -o sphere_meshopt.gltf -cc
gltfpack -i $data/builtin/sphere.gltf -o sphere_meshopt.glb -cc
draco_transcoder -i $data/builtin/sphere.gltf -o sphere_draco.gltf
# On one line, like gltfpack's, so that the unit tests can edit it by string.
python3 -c "import json; d = json.load(open('sphere_draco.gltf')); json.dump(d, open('sphere_draco.gltf', 'w'), separators=(',', ':'))"
draco_transcoder -i $data/builtin/sphere.gltf -o sphere_draco.glb
python3 - <<'PY'
import base64, json, subprocess
src = json.load(open("../assets/texture_transform.gltf"))
png = base64.b64decode(src["images"][0]["uri"].split(",", 1)[1])
open("checker.png", "wb").write(png)
subprocess.run(["cwebp", "-quiet", "-lossless", "checker.png", "-o", "checker.webp"], check=True)
open("checker.ktx2", "wb").write(bytes([0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A]) + bytes(68))
def variant(name, texture_ext, images, used, required, source=True):
    d = json.loads(json.dumps(src))
    d["images"] = images
    t = d["textures"][0]
    if source: t["source"] = 0
    else: del t["source"]
    t["extensions"] = texture_ext
    d["extensionsUsed"] = d.get("extensionsUsed", []) + used
    if required: d["extensionsRequired"] = d.get("extensionsRequired", []) + required
    json.dump(d, open(name, "w"), indent=1)
png_img = {"uri": "checker.png"}
variant("checker_webp.gltf", {"EXT_texture_webp": {"source": 1}}, [png_img, {"uri": "checker.webp", "mimeType": "image/webp"}],
        ["EXT_texture_webp"], [])
variant("checker_webp_only.gltf", {"EXT_texture_webp": {"source": 0}}, [{"uri": "checker.webp", "mimeType": "image/webp"}],
        ["EXT_texture_webp"], ["EXT_texture_webp"], source=False)
variant("checker_png.gltf", {}, [png_img], [], [])
variant("checker_basisu.gltf", {"KHR_texture_basisu": {"source": 1}}, [png_img, {"uri": "checker.ktx2", "mimeType": "image/ktx2"}],
        ["KHR_texture_basisu"], [])
variant("checker_basisu_required.gltf", {"KHR_texture_basisu": {"source": 0}}, [{"uri": "checker.ktx2", "mimeType": "image/ktx2"}],
        ["KHR_texture_basisu"], ["KHR_texture_basisu"], source=False)
PY
