#!/usr/bin/env bash
# The cost of --shading pbr against the worksheet's Part 4 on the same scene (docs/pbr.md,
# docs/performance.md): whole `gltf-preview render` processes at 512 x 512, warm caches (one
# run of each first: the prefilter, irradiance and BRDF-table caches, Mesa's shader cache),
# alternating run by run; medians with min and max, and the ratio pbr / Part 4.
#   bench/pbr_bench.sh CLI [SCENE.gltf|.glb ...]
# Without a SCENE it generates a DamagedHelmet-sized one in a temporary folder: 46 592
# triangles (the Khronos DamagedHelmet has 46 356) and five 2048 x 2048 textures (base colour,
# metallicRoughness, normal, occlusion, emissive, as the helmet has), under the nissibeach
# sample's environment. RUNS (default 11) runs of each.
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cli="$1"
shift
runs="${RUNS:-11}"
bench_tmp
scenes=("$@")
if [[ ${#scenes[@]} -eq 0 ]]; then
  python3 - "$tmp" "$src" <<'EOF'
import base64, json, math, os, shutil, struct, sys, zlib
out, src = sys.argv[1], sys.argv[2]
N = 2048
def png(path, row_of):
    raw = bytearray()
    for y in range(N):
        raw += b'\0' + row_of(y)
    def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    with open(path, 'wb') as f:
        f.write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', N, N, 8, 2, 0, 0, 0)) +
                chunk(b'IDAT', zlib.compress(bytes(raw), 6)) + chunk(b'IEND', b''))
# Patterns with detail at every scale (so that the PNGs are not trivially small): per row a
# repeated tile whose phase moves with y.
def pattern(a, b, c):
    def row(y):
        t = bytes(((x * a + y * b) ^ (x * c)) & 255 if k == 0 else ((x * b + y * c) & 255) if k == 1 else
                  ((x ^ y) * a & 255) for x in range(64) for k in range(3))
        return (t * (N // 64))
    return row
png(os.path.join(out, 'base.png'), pattern(3, 5, 7))
png(os.path.join(out, 'mr.png'), pattern(5, 3, 11))
png(os.path.join(out, 'normal.png'), lambda y: bytes([128, 128, 255]) * N if y % 7 else bytes([150, 110, 240]) * N)
png(os.path.join(out, 'occlusion.png'), pattern(7, 11, 3))
png(os.path.join(out, 'emissive.png'), pattern(11, 7, 5))
# A UV sphere of 46 592 triangles (seg 256, rings 91; those at the poles degenerate) with normals and texture coordinates.
seg, rings = 256, 91
pos, nrm, uv, idx = [], [], [], []
for i in range(rings + 1):
    for j in range(seg + 1):
        th, ph = math.pi * i / rings, 2 * math.pi * j / seg
        d = (math.sin(th) * math.sin(ph), math.cos(th), math.sin(th) * math.cos(ph))
        pos += d; nrm += d; uv += (j / seg, i / rings)
for i in range(rings):
    for j in range(seg):
        a, b = i * (seg + 1) + j, (i + 1) * (seg + 1) + j
        idx += (a, b, a + 1, a + 1, b, b + 1)
blob = struct.pack('<%df' % len(pos), *pos) + struct.pack('<%df' % len(nrm), *nrm) + \
       struct.pack('<%df' % len(uv), *uv) + struct.pack('<%dI' % len(idx), *idx)
with open(os.path.join(out, 'helmet_sized.bin'), 'wb') as f: f.write(blob)
nv = len(pos) // 3
views = [(0, 12 * nv, 34962), (12 * nv, 12 * nv, 34962), (24 * nv, 8 * nv, 34962), (32 * nv, 4 * len(idx), 34963)]
env = json.load(open(os.path.join(src, 'samples/nissibeach/nissibeach.gltf')))
ibl = env['extensions']['EXT_lights_image_based']
faces = [env['images'][i]['uri'] for i in ibl['lights'][0]['specularImages'][0]]
for f in faces: shutil.copy(os.path.join(src, 'samples/nissibeach', f), out)
images = [{'uri': u} for u in ['base.png', 'mr.png', 'normal.png', 'occlusion.png', 'emissive.png'] + faces]
light = dict(ibl['lights'][0]); light['specularImages'] = [[5, 6, 7, 8, 9, 10]]
g = {'asset': {'version': '2.0'}, 'extensionsUsed': ['EXT_lights_image_based'],
     'extensions': {'EXT_lights_image_based': {'lights': [light]}},
     'scene': 0, 'scenes': [{'nodes': [0], 'extensions': {'EXT_lights_image_based': {'light': 0}}}],
     'nodes': [{'mesh': 0}],
     'meshes': [{'primitives': [{'attributes': {'POSITION': 0, 'NORMAL': 1, 'TEXCOORD_0': 2}, 'indices': 3, 'material': 0}]}],
     'materials': [{'pbrMetallicRoughness': {'baseColorTexture': {'index': 0}, 'metallicRoughnessTexture': {'index': 1}},
                    'normalTexture': {'index': 2}, 'occlusionTexture': {'index': 3},
                    'emissiveTexture': {'index': 4}, 'emissiveFactor': [1, 1, 1]}],
     'textures': [{'source': i} for i in range(5)], 'images': images,
     'buffers': [{'uri': 'helmet_sized.bin', 'byteLength': len(blob)}],
     'bufferViews': [{'buffer': 0, 'byteOffset': o, 'byteLength': n, 'target': t} for o, n, t in views],
     'accessors': [{'bufferView': 0, 'componentType': 5126, 'count': nv, 'type': 'VEC3', 'min': [-1, -1, -1], 'max': [1, 1, 1]},
                   {'bufferView': 1, 'componentType': 5126, 'count': nv, 'type': 'VEC3'},
                   {'bufferView': 2, 'componentType': 5126, 'count': nv, 'type': 'VEC2'},
                   {'bufferView': 3, 'componentType': 5125, 'count': len(idx), 'type': 'SCALAR'}]}
json.dump(g, open(os.path.join(out, 'helmet_sized.gltf'), 'w'))
print('generated %s: %d triangles, five %dx%d textures' % (os.path.join(out, 'helmet_sized.gltf'), len(idx) // 3, N, N))
EOF
  scenes=("$tmp/helmet_sized.gltf")
fi
echo "machine: $(machine), load average $(load_average)"
declare -A t
for scene in "${scenes[@]}"; do
  for side in part4 pbr; do  # warm the caches
    "$cli" render "$scene" --size 512 $([[ $side == pbr ]] && echo --shading pbr || echo --part 4) -q -o "$tmp/warm.png"
  done
  for ((i = 0; i < runs; i++)); do
    for side in part4 pbr; do
      s=$(now)
      "$cli" render "$scene" --size 512 $([[ $side == pbr ]] && echo --shading pbr || echo --part 4) -q -o "$tmp/$side.png"
      t[$scene.$side]+="$(echo "$(now) - $s" | bc) "
    done
  done
  # shellcheck disable=SC2086
  p4=$(median ${t[$scene.part4]}) pb=$(median ${t[$scene.pbr]})
  echo "$(basename "$scene"), 512x512, $runs runs each, alternating, warm cache (wall s median (min..max)):"
  # shellcheck disable=SC2086
  echo "  --part 4 (worksheet):  $(stats ${t[$scene.part4]})"
  # shellcheck disable=SC2086
  echo "  --shading pbr:         $(stats ${t[$scene.pbr]})"
  echo "  ratio pbr / Part 4:    $(echo "scale=3; $pb / $p4" | bc)"
done
