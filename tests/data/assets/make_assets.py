#!/usr/bin/env python3
"""Writes the small hand-made glTF files of tests/data/assets/ (issue 9: real assets).

Each file exercises one feature with embedded data: URIs, so a test needs nothing else.
Run from anywhere: python3 tests/data/assets/make_assets.py (rewrites the .gltf files here).
"""
import base64
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))

FLOAT, BYTE, UBYTE, SHORT, USHORT, UINT = 5126, 5120, 5121, 5122, 5123, 5125
FMT = {FLOAT: "f", BYTE: "b", UBYTE: "B", SHORT: "h", USHORT: "H", UINT: "I"}
SIZE = {FLOAT: 4, BYTE: 1, UBYTE: 1, SHORT: 2, USHORT: 2, UINT: 4}
NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def png(width, height, rows, channels):
    """A PNG of 8-bit RGB or RGBA pixels, `rows` top row first, each a list of tuples."""
    color_type = {3: 2, 4: 6}[channels]
    raw = b"".join(b"\0" + bytes(c for px in row for c in px) for row in rows)

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def data_uri(mime, data):
    return "data:%s;base64,%s" % (mime, base64.b64encode(data).decode())


class Gltf:
    def __init__(self):
        self.j = {"asset": {"version": "2.0", "generator": "gltf-preview tests/data/assets/make_assets.py"}}
        self.bin = bytearray()

    def add(self, key, obj):
        self.j.setdefault(key, []).append(obj)
        return len(self.j[key]) - 1

    def view(self, data):
        while len(self.bin) % 4:
            self.bin.append(0)
        offset = len(self.bin)
        self.bin += data
        return self.add("bufferViews", {"buffer": 0, "byteOffset": offset, "byteLength": len(data)})

    def accessor(self, values, type_, ctype=FLOAT, normalized=False, minmax=False, sparse=None, no_view=False):
        n = NCOMP[type_]
        flat = [x for v in values for x in (v if isinstance(v, (list, tuple)) else [v])]
        acc = {"componentType": ctype, "count": len(flat) // n, "type": type_}
        if not no_view:
            acc["bufferView"] = self.view(struct.pack("<%d%s" % (len(flat), FMT[ctype]), *flat))
        if normalized:
            acc["normalized"] = True
        if minmax:
            acc["min"] = [min(flat[i::n]) for i in range(n)]
            acc["max"] = [max(flat[i::n]) for i in range(n)]
        if sparse:
            indices, svalues = sparse
            sflat = [x for v in svalues for x in v]
            acc["sparse"] = {
                "count": len(indices),
                "indices": {"bufferView": self.view(struct.pack("<%dH" % len(indices), *indices)),
                            "componentType": USHORT},
                "values": {"bufferView": self.view(struct.pack("<%d%s" % (len(sflat), FMT[ctype]), *sflat))},
            }
        return self.add("accessors", acc)

    def image(self, data):
        return self.add("images", {"uri": data_uri("image/png", data)})

    def write(self, name):
        if self.bin:
            self.j["buffers"] = [{"byteLength": len(self.bin),
                                  "uri": data_uri("application/octet-stream", bytes(self.bin))}]
        with open(os.path.join(HERE, name), "w") as f:
            json.dump(self.j, f, indent=1)
            f.write("\n")


# The unit quad in the XY plane facing +Z (counter-clockwise seen from +Z), top-left first
# in UV: v = 0 is the top edge (glTF).
QUAD_POS = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)]
QUAD_UV = [(0, 1), (1, 1), (1, 0), (0, 0)]
QUAD_TRI = [0, 1, 2, 0, 2, 3]


def quad(g, material=None, uv=True, uv1=None, normals=None, positions=QUAD_POS, indices=QUAD_TRI, mode=None):
    attrs = {"POSITION": g.accessor(positions, "VEC3", minmax=True)}
    if normals:
        attrs["NORMAL"] = g.accessor(normals, "VEC3")
    if uv:
        attrs["TEXCOORD_0"] = g.accessor(uv if isinstance(uv, list) else QUAD_UV, "VEC2")
    if uv1:
        attrs["TEXCOORD_1"] = g.accessor(uv1, "VEC2")
    prim = {"attributes": attrs}
    if indices is not None:
        prim["indices"] = g.accessor(indices, "SCALAR", USHORT)
    if material is not None:
        prim["material"] = material
    if mode is not None:
        prim["mode"] = mode
    return prim


def ortho_camera(g, z=2.0):
    """An orthographic camera at (0, 0, z) looking down -Z that frames the unit quad exactly."""
    cam = g.add("cameras", {"type": "orthographic",
                            "orthographic": {"xmag": 1.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0}})
    return g.add("nodes", {"camera": cam, "translation": [0, 0, z]})


# 2x2 quadrants: top-left red, top-right green, bottom-left blue, bottom-right white.
QUADRANTS = png(2, 2, [[(255, 0, 0), (0, 255, 0)], [(0, 0, 255), (255, 255, 255)]], 3)
NEAREST_CLAMP = {"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}


def unlit_textured(g, texture_info):
    return g.add("materials", {"pbrMetallicRoughness": {"baseColorTexture": texture_info, "metallicFactor": 0.0},
                               "extensions": {"KHR_materials_unlit": {}}})


def quadrant_texture(g):
    sampler = g.add("samplers", NEAREST_CLAMP)
    return g.add("textures", {"source": g.image(QUADRANTS), "sampler": sampler})


def make_modes():
    # The same quad as TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN, one scene each; no NORMAL
    # (flat normals). All three split it along the diagonal 1-3: list 0 1 3, 1 2 3; strip
    # 0 1 3 2; fan 1 2 3 0.
    g = Gltf()
    for mode, idx in ((4, [0, 1, 3, 1, 2, 3]), (5, [0, 1, 3, 2]), (6, [1, 2, 3, 0])):
        m = g.add("meshes", {"primitives": [quad(g, uv=False, indices=idx, mode=mode)]})
        n = g.add("nodes", {"mesh": m})
        g.add("scenes", {"nodes": [n]})
    g.j["scene"] = 0
    g.write("quad_modes.gltf")


def make_points_lines():
    g = Gltf()
    prims = [quad(g, uv=False),
             {"attributes": {"POSITION": g.accessor(QUAD_POS, "VEC3", minmax=True)}, "mode": 0},
             {"attributes": {"POSITION": g.accessor(QUAD_POS, "VEC3", minmax=True)}, "mode": 1}]
    m = g.add("meshes", {"primitives": prims})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m})]})
    g.write("points_lines.gltf")


def make_sparse():
    # POSITION with a sparse substitution: vertex 2 moves from (1, 1, 0) to (2, 2, 0).
    g = Gltf()
    pos = g.accessor(QUAD_POS, "VEC3", sparse=([2], [(2.0, 2.0, 0.0)]))
    g.j["accessors"][pos]["min"] = [-1, -1, 0]
    g.j["accessors"][pos]["max"] = [2, 2, 0]
    # A sparse accessor without a bufferView: zeros, then the substitution.
    zeros = g.accessor([(0, 0, 1)] * 4, "VEC3", no_view=True, sparse=([0, 1, 2, 3], [(0, 0, 1)] * 4))
    prim = {"attributes": {"POSITION": pos, "NORMAL": zeros}, "indices": g.accessor(QUAD_TRI, "SCALAR", USHORT)}
    m = g.add("meshes", {"primitives": [prim]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m})]})
    g.write("sparse.gltf")


def make_skin_morph():
    # A skinned, morphed quad: drawn in its bind pose (no joint motion, morph weights ignored).
    g = Gltf()
    prim = quad(g, uv=False)
    prim["attributes"]["JOINTS_0"] = g.accessor([(0, 0, 0, 0)] * 4, "VEC4", UBYTE)
    prim["attributes"]["WEIGHTS_0"] = g.accessor([(1.0, 0, 0, 0)] * 4, "VEC4")
    prim["targets"] = [{"POSITION": g.accessor([(0, 0, 5.0)] * 4, "VEC3", minmax=True)}]
    m = g.add("meshes", {"primitives": [prim], "weights": [1.0]})
    ibm = g.accessor([(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1)], "MAT4")
    joint = g.add("nodes", {"name": "joint", "rotation": [0, 0, 0.7071068, 0.7071068]})
    skin = g.add("skins", {"joints": [joint], "inverseBindMatrices": ibm})
    n = g.add("nodes", {"mesh": m, "skin": skin})
    g.add("scenes", {"nodes": [n, joint]})
    g.write("skin_morph.gltf")


def make_no_scenes():
    # No "scenes": the two root nodes (quads at x = -2 and x = +2) are rendered.
    g = Gltf()
    m = g.add("meshes", {"primitives": [quad(g, uv=False)]})
    g.add("nodes", {"mesh": m, "translation": [-2, 0, 0]})
    g.add("nodes", {"mesh": m, "translation": [2, 0, 0]})
    g.write("no_scenes.gltf")


def make_extensions():
    g = Gltf()
    m = g.add("meshes", {"primitives": [quad(g, uv=False)]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m})]})
    g.j["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    g.j["extensionsRequired"] = ["EXT_mesh_gpu_instancing"]
    g.write("required_unknown.gltf")

    g = Gltf()
    mat = g.add("materials", {"extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0},
                                             "KHR_materials_sheen": {}}})
    m = g.add("meshes", {"primitives": [quad(g, uv=False, material=mat)]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m})]})
    # Listed twice on purpose: still one warning.
    g.j["extensionsUsed"] = ["KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_materials_clearcoat"]
    g.write("used_unknown.gltf")


def make_quantized():
    # KHR_mesh_quantization as gltfpack writes it: SHORT positions scaled by the node, BYTE
    # normalized normals, UNSIGNED_SHORT normalized texture coordinates.
    g = Gltf()
    pos = g.accessor([(x * 100, y * 100, z) for x, y, z in QUAD_POS], "VEC3", SHORT, minmax=True)
    nrm = g.accessor([(0, 0, 127)] * 4, "VEC3", BYTE, normalized=True)
    uv = g.accessor([(u * 65535, v * 65535) for u, v in QUAD_UV], "VEC2", USHORT, normalized=True)
    prim = {"attributes": {"POSITION": pos, "NORMAL": nrm, "TEXCOORD_0": uv},
            "indices": g.accessor(QUAD_TRI, "SCALAR", UBYTE)}
    m = g.add("meshes", {"primitives": [prim]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m, "scale": [0.01, 0.01, 0.01]})]})
    g.j["extensionsUsed"] = ["KHR_mesh_quantization"]
    g.j["extensionsRequired"] = ["KHR_mesh_quantization"]
    g.write("quantized.gltf")


def make_texture_transform():
    # Scene 0: offset (0, 1) and rotation pi/2: uv' = (v, 1 - u). Seen through the framing
    # orthographic camera the quadrants turn: top-left blue, top-right red, bottom-left white,
    # bottom-right green. Scene 1: scale (2, 2) with clamping: the top-left quarter of the
    # quad shows the whole texture.
    g = Gltf()
    tex = quadrant_texture(g)
    rot = unlit_textured(g, {"index": tex, "extensions": {"KHR_texture_transform": {
        "offset": [0.0, 1.0], "rotation": math.pi / 2}}})
    scl = unlit_textured(g, {"index": tex, "extensions": {"KHR_texture_transform": {"scale": [2.0, 2.0]}}})
    for mat in (rot, scl):
        m = g.add("meshes", {"primitives": [quad(g, material=mat)]})
        g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m}), ortho_camera(g)]})
    g.j["extensionsUsed"] = ["KHR_texture_transform", "KHR_materials_unlit"]
    g.j["extensionsRequired"] = ["KHR_texture_transform"]
    g.write("texture_transform.gltf")


def make_texcoord1():
    # TEXCOORD_0 is a constant (the red texel everywhere), TEXCOORD_1 the real mapping. Scene 0
    # reads set 1 by texCoord: 1; scene 1 by KHR_texture_transform's texCoord override.
    g = Gltf()
    tex = quadrant_texture(g)
    by_texcoord = unlit_textured(g, {"index": tex, "texCoord": 1})
    by_override = unlit_textured(g, {"index": tex, "texCoord": 0,
                                     "extensions": {"KHR_texture_transform": {"texCoord": 1}}})
    for mat in (by_texcoord, by_override):
        m = g.add("meshes", {"primitives": [quad(g, material=mat, uv=[(0.25, 0.25)] * 4, uv1=QUAD_UV)]})
        g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m}), ortho_camera(g)]})
    g.j["extensionsUsed"] = ["KHR_texture_transform", "KHR_materials_unlit"]
    g.write("texcoord1.gltf")


def make_double_sided():
    # Seen from +Z. Scene 0: two quads wound to face -Z (their back toward the camera) with
    # normals (0, -0.6, -0.8): the left one single-sided (culled), the right one double-sided
    # (drawn, its normal turned toward the eye: (0, 0.6, 0.8)). Scene 1: the reference, a
    # front-facing single-sided quad on the right with normal (0, 0.6, 0.8).
    g = Gltf()
    back = [(x, y, z) for x, y, z in QUAD_POS]
    back_tri = [0, 2, 1, 0, 3, 2]
    single = g.add("materials", {"doubleSided": False})
    double = g.add("materials", {"doubleSided": True})
    away = [(0, -0.6, -0.8)] * 4
    toward = [(0, 0.6, 0.8)] * 4
    m_single = g.add("meshes", {"primitives": [quad(g, material=single, uv=False, normals=away, positions=back,
                                                    indices=back_tri)]})
    m_double = g.add("meshes", {"primitives": [quad(g, material=double, uv=False, normals=away, positions=back,
                                                    indices=back_tri)]})
    m_ref = g.add("meshes", {"primitives": [quad(g, material=single, uv=False, normals=toward)]})
    cam = g.add("cameras", {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100.0}})
    cam_node = g.add("nodes", {"camera": cam, "translation": [0, 0, 6]})
    left = g.add("nodes", {"mesh": m_single, "translation": [-1.2, 0, 0]})
    right = g.add("nodes", {"mesh": m_double, "translation": [1.2, 0, 0]})
    g.add("scenes", {"nodes": [left, right, cam_node]})
    ref = g.add("nodes", {"mesh": m_ref, "translation": [1.2, 0, 0]})
    cam_node2 = g.add("nodes", {"camera": cam, "translation": [0, 0, 6]})
    g.add("scenes", {"nodes": [ref, cam_node2]})
    g.write("double_sided.gltf")


def make_alpha():
    # Scene 0, MASK: a 2x1 texture, left texel alpha 0.2, right texel alpha 0.9, cutoff 0.5:
    # the left half of the quad is discarded. Scene 1, BLEND: two unlit half-transparent quads,
    # the near one red (z = 0.5) listed before the far one green (z = 0): drawn back to front,
    # green first, whatever the file order.
    g = Gltf()
    sampler = g.add("samplers", NEAREST_CLAMP)
    tex = g.add("textures", {"source": g.image(png(2, 1, [[(255, 255, 255, 51), (255, 255, 255, 230)]], 4)),
                             "sampler": sampler})
    mask = g.add("materials", {"alphaMode": "MASK", "alphaCutoff": 0.5,
                               "pbrMetallicRoughness": {"baseColorTexture": {"index": tex}},
                               "extensions": {"KHR_materials_unlit": {}}})
    m = g.add("meshes", {"primitives": [quad(g, material=mask)]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m}), ortho_camera(g)]})
    red = g.add("materials", {"alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 0.5]},
                              "extensions": {"KHR_materials_unlit": {}}})
    green = g.add("materials", {"alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [0, 1, 0, 0.5]},
                                "extensions": {"KHR_materials_unlit": {}}})
    m_red = g.add("meshes", {"primitives": [quad(g, material=red, uv=False)]})
    m_green = g.add("meshes", {"primitives": [quad(g, material=green, uv=False)]})
    near = g.add("nodes", {"mesh": m_red, "translation": [0, 0, 0.5]})
    far = g.add("nodes", {"mesh": m_green})
    g.add("scenes", {"nodes": [near, far, ortho_camera(g)]})
    g.j["extensionsUsed"] = ["KHR_materials_unlit"]
    g.write("alpha.gltf")


def make_unlit():
    # Unlit, linear base colour (0.5, 0.25, 1.0): the output is its sRGB encode (188, 137, 255).
    g = Gltf()
    mat = g.add("materials", {"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1.0, 1.0]},
                              "extensions": {"KHR_materials_unlit": {}}})
    m = g.add("meshes", {"primitives": [quad(g, material=mat, uv=False)]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m}), ortho_camera(g)]})
    g.j["extensionsUsed"] = ["KHR_materials_unlit"]
    g.j["extensionsRequired"] = ["KHR_materials_unlit"]
    g.write("unlit.gltf")


def make_cameras():
    # An orthographic camera looking down -Z at a mirror quad (Parts 2-4: the background
    # direction is the forward axis for every pixel); a scaled camera node (a warning).
    g = Gltf()
    m = g.add("meshes", {"primitives": [quad(g, uv=False, normals=[(0, 0, 1)] * 4,
                                             positions=[(x * 0.5, y * 0.5, z) for x, y, z in QUAD_POS])]})
    cam = g.add("cameras", {"type": "orthographic",
                            "orthographic": {"xmag": 1.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0}})
    node = g.add("nodes", {"mesh": m})
    # Pitched 15 degrees down, then yawed 10 degrees about +Y: the reflected direction keeps
    # clear of the built-in sky's checker-cell edges (an edge at x = 0 would split the quad).
    cp, sp = math.cos(math.radians(-7.5)), math.sin(math.radians(-7.5))
    cy, sy = math.cos(math.radians(5)), math.sin(math.radians(5))
    # q = yaw * pitch, (x, y, z, w)
    q = [cy * sp, sy * cp, -sy * sp, cy * cp]
    x, y, z, w = q
    # The forward axis R(q) * (0, 0, -1); the camera sits 2.5 m back along it from the quad.
    forward = (-(2 * (x * z + w * y)), -(2 * (y * z - w * x)), -(1 - 2 * (x * x + y * y)))
    cam_node = g.add("nodes", {"camera": cam, "translation": [-2.5 * f for f in forward], "rotation": q})
    g.add("scenes", {"nodes": [node, cam_node]})
    g.write("ortho_camera.gltf")

    g = Gltf()
    m = g.add("meshes", {"primitives": [quad(g, uv=False)]})
    cam = g.add("cameras", {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m}),
                               g.add("nodes", {"camera": cam, "translation": [0, 0, 5], "scale": [2, 2, 2]})]})
    g.write("scaled_camera.gltf")


def make_samplers():
    # Texture 0: MIRRORED_REPEAT across u (S), CLAMP_TO_EDGE along v (T), NEAREST_MIPMAP_NEAREST
    # / NEAREST: mipmaps generated. Texture 1: the same image, LINEAR / LINEAR, REPEAT: no
    # mipmaps. The quad's u runs 0..2, so with mirroring its columns read red green green red.
    g = Gltf()
    image = g.image(png(2, 1, [[(255, 0, 0), (0, 255, 0)]], 3))
    s0 = g.add("samplers", {"magFilter": 9728, "minFilter": 9984, "wrapS": 33648, "wrapT": 33071})
    s1 = g.add("samplers", {"magFilter": 9729, "minFilter": 9729, "wrapS": 10497, "wrapT": 10497})
    t0 = g.add("textures", {"source": image, "sampler": s0})
    image1 = g.image(png(2, 1, [[(255, 0, 0), (0, 255, 0)]], 3))
    t1 = g.add("textures", {"source": image1, "sampler": s1})
    uv2 = [(2 * u, v) for u, v in QUAD_UV]
    mirrored = unlit_textured(g, {"index": t0})
    plain = unlit_textured(g, {"index": t1})
    m0 = g.add("meshes", {"primitives": [quad(g, material=mirrored, uv=uv2)]})
    m1 = g.add("meshes", {"primitives": [quad(g, material=plain, uv=uv2)]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m0}), ortho_camera(g)]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m1}), ortho_camera(g)]})
    g.j["extensionsUsed"] = ["KHR_materials_unlit"]
    g.write("samplers.gltf")


def make_mirrored():
    # A node scale of (-1, 1, 1) mirrors the quad: its winding reverses (glTF), so it still
    # faces the camera at +Z and is not culled.
    g = Gltf()
    m = g.add("meshes", {"primitives": [quad(g, uv=False)]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m, "scale": [-1, 1, 1]}), ortho_camera(g)]})
    g.write("mirrored.gltf")


def make_packed_maps():
    # A pbr material with five 4 x 4 maps of one size read the same way: the plan packs its
    # roughness and metal into the normal and emissive maps' alpha and its occlusion into the
    # base colour's (viewer/plan/plan.h); tests/gl/configure_test.cpp switches to it and back.
    g = Gltf()

    def texture(seed):
        rows = [[tuple((x * 67 + y * 29 + c * 101 + seed * 53) % 256 for c in range(3)) for x in range(4)]
                for y in range(4)]
        return g.add("textures", {"source": g.image(png(4, 4, rows, 3))})
    base, mr, normal, occlusion, emissive = (texture(k) for k in range(5))
    mat = g.add("materials", {"pbrMetallicRoughness": {"baseColorTexture": {"index": base},
                                                       "metallicRoughnessTexture": {"index": mr}},
                              "normalTexture": {"index": normal}, "occlusionTexture": {"index": occlusion},
                              "emissiveTexture": {"index": emissive}, "emissiveFactor": [0.6, 0.6, 0.6]})
    m = g.add("meshes", {"primitives": [quad(g, material=mat, normals=[(0, 0, 1)] * 4)]})
    g.add("scenes", {"nodes": [g.add("nodes", {"mesh": m, "rotation": [0.2588, 0, 0, 0.9659]})]})
    g.write("packed_maps.gltf")


if __name__ == "__main__":
    for make in (make_modes, make_points_lines, make_sparse, make_skin_morph, make_no_scenes, make_extensions,
                 make_quantized, make_texture_transform, make_texcoord1, make_double_sided, make_alpha,
                 make_unlit, make_cameras, make_samplers, make_mirrored, make_packed_maps):
        make()
