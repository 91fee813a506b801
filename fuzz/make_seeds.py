#!/usr/bin/env python3
"""Writes the fuzz harnesses' committed seeds (fuzz/seeds/{container,loader,image}/):
small inputs, a few hundred bytes to a few KB each, so that libFuzzer runs fast and deep.

image/   PNG in every colour type and bit depth (palette, tRNS, 16 bits, Adam7), JPEG
         (baseline, progressive, grey, 4:2:0, restart markers) through libjpeg-turbo, and
         Radiance HDR (flat and run-length encoded), OpenEXR (scanline uncompressed and
         ZIPS, tiled uncompressed; written here after the OpenEXR file layout).
loader/  one-triangle assets that reach every layer: data: buffers, GLB with BIN images,
         external .bin/.png files, textures, cameras, an EXT_lights_image_based light.
container/ the loader seeds and GLB headers with odd chunk layouts.
Run it again after editing; it is deterministic."""
import base64, ctypes, ctypes.util, json, os, shutil, struct, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SEEDS = os.path.join(HERE, 'seeds')

def out(kind, name, data):
    d = os.path.join(SEEDS, kind)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), 'wb') as f:
        f.write(data)

# ---- PNG -----------------------------------------------------------------------------
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d))

CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}
ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]

def pack_row(samples, depth):
    if depth >= 8:
        return b''.join(s.to_bytes(depth // 8, 'big') for s in samples)
    bits, out_b, n = 0, bytearray(), 0
    for s in samples:
        bits = (bits << depth) | s
        n += depth
        if n == 8:
            out_b.append(bits); bits, n = 0, 0
    if n: out_b.append(bits << (8 - n))
    return bytes(out_b)

def png(w, h, color, depth, pixel, interlace=False, plte=None, trns=None, extra=b''):
    """pixel(x, y) -> tuple of samples for colour type `color` at bit `depth`."""
    ch = CHANNELS[color]
    def raw_for(xs, ys):
        rows = b''
        for y in ys:
            samples = [s for x in xs for s in pixel(x, y)[:ch]]
            rows += b'\x00' + pack_row(samples, depth)
        return rows
    if interlace:
        raw = b''
        for x0, y0, dx, dy in ADAM7:
            xs, ys = list(range(x0, w, dx)), list(range(y0, h, dy))
            if xs and ys: raw += raw_for(xs, ys)
    else:
        raw = raw_for(list(range(w)), list(range(h)))
    body = chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, depth, color, 0, 0, 1 if interlace else 0))
    if plte: body += chunk(b'PLTE', plte)
    if trns is not None: body += chunk(b'tRNS', trns)
    body += extra + chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b'')
    return b'\x89PNG\r\n\x1a\n' + body

def grad(maxv):
    return lambda x, y: ((x * 37 + y * 11) % (maxv + 1), (x * 5 + y * 29) % (maxv + 1),
                         (x * 13 + y * 3) % (maxv + 1), (x + y * 7) % (maxv + 1))

def write_pngs():
    for depth in (1, 2, 4, 8, 16):
        out('image', 'grey%d.png' % depth, png(9, 7, 0, depth, grad((1 << depth) - 1)))
    out('image', 'grey8_trns.png', png(8, 8, 0, 8, grad(255), trns=struct.pack('>H', 11)))
    out('image', 'grey_alpha8.png', png(8, 6, 4, 8, grad(255)))
    out('image', 'grey_alpha16.png', png(5, 5, 4, 16, grad(65535)))
    out('image', 'rgb8.png', png(8, 8, 2, 8, grad(255)))
    out('image', 'rgb16.png', png(6, 4, 2, 16, grad(65535)))
    out('image', 'rgb8_trns.png', png(6, 6, 2, 8, grad(255), trns=struct.pack('>HHH', 0, 5, 13)))
    out('image', 'rgba8.png', png(8, 8, 6, 8, grad(255)))
    out('image', 'rgba16.png', png(4, 4, 6, 16, grad(65535)))
    out('image', 'rgba8_adam7.png', png(13, 11, 6, 8, grad(255), interlace=True))
    out('image', 'grey2_adam7.png', png(10, 9, 0, 2, grad(3), interlace=True))
    pal = bytes(v for i in range(16) for v in (i * 16, 255 - i * 16, (i * 73) % 256))
    for depth in (1, 2, 4, 8):
        n = min(16, 1 << depth)
        out('image', 'palette%d.png' % depth, png(9, 5, 3, depth, grad(n - 1), plte=pal[:3 * n]))
    out('image', 'palette8_trns.png', png(8, 8, 3, 8, grad(15), plte=pal, trns=bytes(range(0, 256, 32))))
    text = chunk(b'tEXt', b'Comment\x00seed') + chunk(b'gAMA', struct.pack('>I', 45455)) + \
        chunk(b'sRGB', b'\x00') + chunk(b'pHYs', struct.pack('>IIB', 2835, 2835, 1))
    out('image', 'rgb8_ancillary.png', png(4, 4, 2, 8, grad(255), extra=text))

# ---- JPEG through libjpeg-turbo (ctypes) ----------------------------------------------
def write_jpegs():
    tj = ctypes.CDLL(ctypes.util.find_library('turbojpeg') or 'libturbojpeg.so.0')
    tj.tjInitCompress.restype = ctypes.c_void_p
    tj.tjCompress2.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                               ctypes.c_int, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_ulong),
                               ctypes.c_int, ctypes.c_int, ctypes.c_int]
    tj.tjFree.argtypes = [ctypes.c_void_p]
    tj.tjDestroy.argtypes = [ctypes.c_void_p]
    TJPF_RGB, TJPF_GRAY = 0, 6
    TJSAMP = {'444': 0, '422': 1, '420': 2, 'gray': 3, '440': 4}
    PROGRESSIVE = 16384
    def jpeg(w, h, samp, quality, flags=0):
        grey = samp == 'gray'
        px = bytes(v for y in range(h) for x in range(w)
                   for v in ((((x * 7) ^ (y * 13)) & 255,) if grey else ((x * 16) & 255, (y * 16) & 255, ((x + y) * 8) & 255)))
        h_ = ctypes.c_void_p(tj.tjInitCompress())
        buf, size = ctypes.c_void_p(), ctypes.c_ulong(0)
        if tj.tjCompress2(h_, px, w, 0, h, TJPF_GRAY if grey else TJPF_RGB, ctypes.byref(buf), ctypes.byref(size),
                          TJSAMP[samp], quality, flags) != 0:
            raise SystemExit('tjCompress2 failed')
        data = ctypes.string_at(buf, size.value)
        tj.tjFree(buf); tj.tjDestroy(h_)
        return data
    out('image', 'baseline444.jpg', jpeg(16, 16, '444', 90))
    out('image', 'baseline420.jpg', jpeg(17, 15, '420', 75))
    out('image', 'baseline422.jpg', jpeg(24, 8, '422', 60))
    out('image', 'baseline440.jpg', jpeg(8, 24, '440', 50))
    out('image', 'grey.jpg', jpeg(16, 9, 'gray', 80))
    out('image', 'progressive420.jpg', jpeg(16, 16, '420', 85, PROGRESSIVE))
    out('image', 'progressive_grey.jpg', jpeg(9, 9, 'gray', 70, PROGRESSIVE))
    base = jpeg(32, 16, '444', 90)
    out('image', 'truncated.jpg', base[:len(base) * 2 // 3])
    return jpeg

# ---- Radiance HDR --------------------------------------------------------------------
def rgbe(r, g, b):
    import math
    m = max(r, g, b)
    if m < 1e-32: return bytes(4)
    mant, e = math.frexp(m)
    s = mant * 256.0 / m
    return bytes((int(r * s), int(g * s), int(b * s), e + 128))

def write_hdrs():
    w, h = 8, 4
    px = [rgbe(0.1 * x, 0.2 * y, 1.5) for y in range(h) for x in range(w)]
    head = b'#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n-Y %d +X %d\n' % (h, w)
    out('image', 'flat.hdr', head + b''.join(px))
    # New-style run-length encoding needs 8 <= width < 32768.
    w = 16
    rows = b''
    for y in range(2):
        pixels = [rgbe(0.5, 0.25 + 0.01 * x, 2.0) for x in range(w)]
        rows += bytes((2, 2, w >> 8, w & 255))
        for c in range(4):
            comp = bytes(p[c] for p in pixels)
            rows += bytes((128 + 8,)) + comp[:1] + bytes((8,)) + comp[8:16]
    out('image', 'rle.hdr', b'#?RGBE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X %d\n' % w + rows)

# ---- OpenEXR (single part, half RGB; all three decode to the same 8 x 4 pixels) ---------
def exr_attr(name, kind, value): return name + b'\0' + kind + b'\0' + struct.pack('<i', len(value)) + value

def exr_header(w, h, compression, tiles=None):
    chlist = b''.join(c + b'\0' + struct.pack('<iB3xii', 1, 0, 1, 1) for c in (b'B', b'G', b'R')) + b'\0'
    box = struct.pack('<iiii', 0, 0, w - 1, h - 1)
    attrs = [exr_attr(b'channels', b'chlist', chlist), exr_attr(b'compression', b'compression', bytes((compression,))),
             exr_attr(b'dataWindow', b'box2i', box), exr_attr(b'displayWindow', b'box2i', box),
             exr_attr(b'lineOrder', b'lineOrder', b'\0'), exr_attr(b'pixelAspectRatio', b'float', f32(1.0)),
             exr_attr(b'screenWindowCenter', b'v2f', f32(0.0, 0.0)), exr_attr(b'screenWindowWidth', b'float', f32(1.0))]
    if tiles: attrs.append(exr_attr(b'tiles', b'tiledesc', struct.pack('<IIB', tiles[0], tiles[1], 0)))
    return b'\x76\x2f\x31\x01' + struct.pack('<I', 2 | (0x200 if tiles else 0)) + b''.join(sorted(attrs)) + b'\0'

def exr_value(c, x, y): return 0.1 * (c + 1) + 0.05 * x + 0.2 * y

def exr_zip(raw):
    # OpenEXR's ZIP: the bytes split into even and odd halves, delta-predicted, then zlib.
    t = raw[0::2] + raw[1::2]
    return zlib.compress(bytes([t[0]] + [(t[i] - t[i - 1] + 128 + 256) & 255 for i in range(1, len(t))]), 9)

def exr_file(head, blocks):
    at, offsets = len(head) + 8 * len(blocks), []
    for b in blocks:
        offsets.append(at)
        at += len(b)
    return head + struct.pack('<%dQ' % len(blocks), *offsets) + b''.join(blocks)

def write_exrs():
    w, h = 8, 4
    for name, compression in (('scanline_none.exr', 0), ('scanline_zips.exr', 2)):
        blocks = []
        for y in range(h):  # a block is one scanline: each channel's row of halves in turn
            data = b''.join(struct.pack('<%de' % w, *[exr_value(c, x, y) for x in range(w)]) for c in range(3))
            if compression == 2: data = exr_zip(data)
            blocks.append(struct.pack('<ii', y, len(data)) + data)
        out('image', name, exr_file(exr_header(w, h, compression), blocks))
    blocks = []
    for tx in range(2):  # 4 x 4 tiles, one level
        data = b''.join(struct.pack('<4e', *[exr_value(c, 4 * tx + x, y) for x in range(4)]) for y in range(h) for c in range(3))
        blocks.append(struct.pack('<iiiii', tx, 0, 0, 0, len(data)) + data)
    out('image', 'tiled_none.exr', exr_file(exr_header(w, h, 0, tiles=(4, 4)), blocks))

# ---- glTF ----------------------------------------------------------------------------
def f32(*v): return struct.pack('<%df' % len(v), *v)
BIN = f32(0, 0, 0, 1, 0, 0, 0, 1, 0) + f32(0, 0, 1, 0, 0, 1, 0, 0, 1) + f32(0, 0, 1, 0, 0, 1) + \
    struct.pack('<3H', 0, 1, 2) + b'\0\0'

def data_uri(b, mime='application/octet-stream'):
    return 'data:%s;base64,%s' % (mime, base64.b64encode(b).decode())

def doc(buffer_uri=None):
    d = {
        'asset': {'version': '2.0'}, 'scene': 0, 'scenes': [{'nodes': [0]}],
        'nodes': [{'mesh': 0, 'translation': [0, 0, -0.5]}],
        'meshes': [{'primitives': [{'attributes': {'POSITION': 0, 'NORMAL': 1, 'TEXCOORD_0': 2}, 'indices': 3}]}],
        'buffers': [{'byteLength': len(BIN)}],
        'bufferViews': [{'buffer': 0, 'byteOffset': 0, 'byteLength': 36}, {'buffer': 0, 'byteOffset': 36, 'byteLength': 36},
                        {'buffer': 0, 'byteOffset': 72, 'byteLength': 24}, {'buffer': 0, 'byteOffset': 96, 'byteLength': 6}],
        'accessors': [
            {'bufferView': 0, 'componentType': 5126, 'count': 3, 'type': 'VEC3', 'min': [0, 0, 0], 'max': [1, 1, 0]},
            {'bufferView': 1, 'componentType': 5126, 'count': 3, 'type': 'VEC3'},
            {'bufferView': 2, 'componentType': 5126, 'count': 3, 'type': 'VEC2'},
            {'bufferView': 3, 'componentType': 5123, 'count': 3, 'type': 'SCALAR'}],
    }
    if buffer_uri is not None: d['buffers'][0]['uri'] = buffer_uri
    return d

def js(d): return json.dumps(d, separators=(',', ':')).encode()

def glb(json_bytes, bin_bytes):
    json_bytes += b' ' * (-len(json_bytes) % 4)
    bin_bytes += b'\0' * (-len(bin_bytes) % 4)
    body = struct.pack('<I4s', len(json_bytes), b'JSON') + json_bytes
    if bin_bytes: body += struct.pack('<I4s', len(bin_bytes), b'BIN\0') + bin_bytes
    return struct.pack('<4sII', b'glTF', 2, 12 + len(body)) + body

def textured(d, images, normal=True):
    d['images'] = images
    d['samplers'] = [{'magFilter': 9729, 'minFilter': 9987, 'wrapS': 10497, 'wrapT': 33648}]
    d['textures'] = [{'source': i, 'sampler': 0} for i in range(len(images))]
    mat = {'pbrMetallicRoughness': {'baseColorTexture': {'index': 0}, 'metallicFactor': 1, 'roughnessFactor': 0}}
    if normal and len(images) > 1: mat['normalTexture'] = {'index': 1, 'scale': 0.8}
    d['materials'] = [mat]
    d['meshes'][0]['primitives'][0]['material'] = 0
    return d

def ibl(d, face_uri):
    d['extensionsUsed'] = ['EXT_lights_image_based']
    start = len(d.get('images', []))
    d.setdefault('images', []).extend({'uri': face_uri} for _ in range(6))
    d['extensions'] = {'EXT_lights_image_based': {'lights': [{
        'intensity': 1.0, 'rotation': [0, 0, 0, 1], 'specularImageSize': 4,
        'specularImages': [[start + i for i in range(6)]],
        'irradianceCoefficients': [[0.1, 0.1, 0.1]] * 9}]}}
    d['scenes'][0]['extensions'] = {'EXT_lights_image_based': {'light': 0}}
    return d

def write_gltf(jpeg):
    tex_png = png(4, 4, 2, 8, grad(255))
    nrm_png = png(4, 4, 2, 8, lambda x, y: (128 + x * 8, 128 - y * 8, 255))
    face_png = png(4, 4, 2, 8, lambda x, y: (200, 100 + x * 10, 50 + y * 10))
    tex_jpg = jpeg(8, 8, '420', 80)
    out('loader', 'seed_tex.png', tex_png)
    out('loader', 'seed_face.png', face_png)
    out('loader', 'seed.bin', BIN)
    out('loader', 'triangle_data_uri.gltf', js(doc(data_uri(BIN))))
    out('loader', 'triangle_external.gltf', js(doc('seed.bin')))
    out('loader', 'textured_data_uri.gltf', js(textured(doc(data_uri(BIN)), [
        {'uri': data_uri(tex_png, 'image/png')}, {'uri': data_uri(nrm_png, 'image/png')}])))
    out('loader', 'textured_external.gltf', js(textured(doc('seed.bin'), [{'uri': 'seed_tex.png'}], normal=False)))
    out('loader', 'ibl_external.gltf', js(ibl(doc(data_uri(BIN)), 'seed_face.png')))
    # GLB: the images in the BIN chunk (bufferViews 4 and 5).
    d = doc()
    blob = BIN + tex_jpg + b'\0' * (-len(tex_jpg) % 4)
    d['bufferViews'].append({'buffer': 0, 'byteOffset': len(BIN), 'byteLength': len(tex_jpg)})
    blob += nrm_png
    d['bufferViews'].append({'buffer': 0, 'byteOffset': len(BIN) + len(tex_jpg) + (-len(tex_jpg) % 4),
                             'byteLength': len(nrm_png)})
    d['buffers'][0]['byteLength'] = len(blob)
    textured(d, [{'bufferView': 4, 'mimeType': 'image/jpeg'}, {'bufferView': 5, 'mimeType': 'image/png'}])
    d['cameras'] = [{'type': 'perspective', 'perspective': {'yfov': 0.8, 'znear': 0.1, 'zfar': 100}}]
    d['nodes'].append({'camera': 0, 'translation': [0, 0, 3]})
    d['scenes'][0]['nodes'].append(1)
    out('loader', 'textured.glb', glb(js(d), blob))
    d = doc()
    d['extensionsUsed'] = d['extensionsRequired'] = ['KHR_mesh_quantization']
    d['accessors'][0].update({'componentType': 5122, 'normalized': True})
    d['bufferViews'][0]['byteLength'] = 18
    out('loader', 'quantized.glb', glb(js(d), BIN))
    # Container seeds: the loader's, and GLB layouts with odd chunks.
    for name in os.listdir(os.path.join(SEEDS, 'loader')):
        if name.endswith(('.gltf', '.glb')):
            shutil.copy(os.path.join(SEEDS, 'loader', name), os.path.join(SEEDS, 'container', name))
    j = js(doc())
    out('container', 'glb_json_only.glb', glb(j, b''))
    out('container', 'glb_unknown_chunk.glb', glb(j, BIN) + struct.pack('<I4s', 4, b'XYZW') + b'abcd')
    out('container', 'required_draco.gltf', js(dict(doc(data_uri(BIN)), extensionsRequired=['KHR_draco_mesh_compression'])))
    out('container', 'deep.gltf', b'{"asset":{"version":"2.0"},"extras":' + b'[' * 100 + b']' * 100 + b'}')
    out('container', 'escapes.gltf', b'{"asset":{"version":"2.0","generator":"\\"[{\\\\u005b"},"extensionsRequired":["a\\u0062"]}')

if __name__ == '__main__':
    shutil.rmtree(SEEDS, ignore_errors=True)
    write_pngs()
    jpeg = write_jpegs()
    write_hdrs()
    write_exrs()
    os.makedirs(os.path.join(SEEDS, 'container'), exist_ok=True)
    write_gltf(jpeg)
    for kind in ('container', 'loader', 'image'):
        files = sorted(os.listdir(os.path.join(SEEDS, kind)))
        print('%s: %d seeds, largest %d bytes' % (kind, len(files),
              max(os.path.getsize(os.path.join(SEEDS, kind, f)) for f in files)))
