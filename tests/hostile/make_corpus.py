#!/usr/bin/env python3
"""Writes tests/data/hostile/: one small file per failure kind, named after it.

Each file is a one-triangle asset with one thing broken. Run it again after editing;
the expected messages live in hostile_test.cpp, next to the loader call."""
import base64, copy, json, os, struct, sys, zlib

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..', 'data', 'hostile')
os.makedirs(OUT, exist_ok=True)

def f32(*v): return struct.pack('<%df' % len(v), *v)

POS = f32(0, 0, 0, 1, 0, 0, 0, 1, 0)
NRM = f32(0, 0, 1, 0, 0, 1, 0, 0, 1)
UV = f32(0, 0, 1, 0, 0, 1)
IDX = struct.pack('<3H', 0, 1, 2) + b'\0\0'
BIN = POS + NRM + UV + IDX  # 36 + 36 + 24 + 8 = 104 bytes

def png(w, h, pixels=None):
    def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d))
    ihdr = struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0)
    if pixels is None:  # header only: enough for a probe, never decoded
        return b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr)
    raw = b''.join(b'\0' + pixels for _ in range(h))
    return b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')

def data_uri(b, mime='application/octet-stream'):
    return 'data:%s;base64,%s' % (mime, base64.b64encode(b).decode())

def base(bin_bytes=BIN):
    return {
        'asset': {'version': '2.0'},
        'scene': 0,
        'scenes': [{'nodes': [0]}],
        'nodes': [{'mesh': 0}],
        'meshes': [{'primitives': [{'attributes': {'POSITION': 0, 'NORMAL': 1, 'TEXCOORD_0': 2}, 'indices': 3}]}],
        'buffers': [{'byteLength': len(bin_bytes), 'uri': data_uri(bin_bytes)}],
        'bufferViews': [
            {'buffer': 0, 'byteOffset': 0, 'byteLength': 36},
            {'buffer': 0, 'byteOffset': 36, 'byteLength': 36},
            {'buffer': 0, 'byteOffset': 72, 'byteLength': 24},
            {'buffer': 0, 'byteOffset': 96, 'byteLength': 6},
        ],
        'accessors': [
            {'bufferView': 0, 'componentType': 5126, 'count': 3, 'type': 'VEC3', 'min': [0, 0, 0], 'max': [1, 1, 0]},
            {'bufferView': 1, 'componentType': 5126, 'count': 3, 'type': 'VEC3'},
            {'bufferView': 2, 'componentType': 5126, 'count': 3, 'type': 'VEC2'},
            {'bufferView': 3, 'componentType': 5123, 'count': 3, 'type': 'SCALAR'},
        ],
    }

def write(name, doc):
    with open(os.path.join(OUT, name), 'w') as f:
        json.dump(doc, f, separators=(',', ':'))

def variant(name, edit, bin_bytes=BIN):
    d = base(bin_bytes)
    edit(d)
    write(name, d)

def glb(json_bytes, bin_bytes, version=2, length=None, json_len=None, bin_len=None):
    json_bytes += b' ' * (-len(json_bytes) % 4)
    body = struct.pack('<I', json_len if json_len is not None else len(json_bytes)) + b'JSON' + json_bytes
    if bin_bytes is not None:
        body += struct.pack('<I', bin_len if bin_len is not None else len(bin_bytes)) + b'BIN\0' + bin_bytes
    total = 12 + len(body)
    return b'glTF' + struct.pack('<II', version, length if length is not None else total) + body

def glb_doc():
    d = base()
    d['buffers'] = [{'byteLength': len(BIN)}]
    return json.dumps(d, separators=(',', ':')).encode()

def set_(path, value):
    def edit(d):
        o = d
        for k in path[:-1]: o = o[k]
        o[path[-1]] = value
    return edit

def seq(*edits):
    def edit(d):
        for e in edits: e(d)
    return edit

# --- containers, before tinygltf
with open(os.path.join(OUT, 'not_gltf.gltf'), 'w') as f: f.write('this is not JSON\n')
with open(os.path.join(OUT, 'json_too_deep.gltf'), 'w') as f:
    f.write('{"asset":{"version":"2.0"},"extras":' + '[' * 5000 + ']' * 5000 + '}')
with open(os.path.join(OUT, 'json_syntax_error.gltf'), 'w') as f: f.write('{"asset":{"version":"2.0"},')
for name, blob in {
    'glb_truncated_header.glb': b'glTF\x02\0\0\0',
    'glb_length_mismatch.glb': glb(glb_doc(), BIN, length=4096),
    'glb_json_chunk_overrun.glb': glb(glb_doc(), BIN, json_len=0xFFFFFFF0),
    'glb_bin_chunk_overrun.glb': glb(glb_doc(), BIN, bin_len=0x7FFFFFF0),
    'glb_version_1.glb': glb(glb_doc(), BIN, version=1),
    'glb_json_too_deep.glb': glb(b'{"extras":' + b'[' * 3000 + b']' * 3000 + b'}', None),
}.items():
    with open(os.path.join(OUT, name), 'wb') as f: f.write(blob)

# --- confined file access
variant('buffer_uri_absolute.gltf', set_(['buffers', 0, 'uri'], '/etc/passwd'))
variant('buffer_uri_dotdot.gltf', set_(['buffers', 0, 'uri'], '../hostile/triangle.bin'))
variant('buffer_uri_scheme.gltf', set_(['buffers', 0, 'uri'], 'https://example.com/triangle.bin'))
variant('buffer_uri_nul_byte.gltf', set_(['buffers', 0, 'uri'], 'triangle.bin%00.png'))
variant('buffer_uri_directory.gltf', set_(['buffers', 0, 'uri'], 'a_folder'))
variant('buffer_uri_symlink_escape.gltf', set_(['buffers', 0, 'uri'], 'escape_link.bin'))
variant('buffer_uri_missing.gltf', set_(['buffers', 0, 'uri'], 'missing.bin'))
variant('buffer_uri_ok.gltf', set_(['buffers', 0, 'uri'], 'triangle.bin'))
with open(os.path.join(OUT, 'triangle.bin'), 'wb') as f: f.write(BIN)
os.makedirs(os.path.join(OUT, 'a_folder'), exist_ok=True)
with open(os.path.join(OUT, 'a_folder', 'README.md'), 'w') as f:
    f.write('A folder that buffer_uri_directory.gltf names as its buffer.\n')
link = os.path.join(OUT, 'escape_link.bin')
if not os.path.lexists(link): os.symlink('/etc/hostname', link)

# --- buffer views and accessors
variant('buffer_view_buffer_out_of_range.gltf', set_(['bufferViews', 0, 'buffer'], 4))
variant('buffer_view_overrun.gltf', set_(['bufferViews', 3, 'byteLength'], 600))
variant('buffer_view_stride_too_small.gltf', set_(['bufferViews', 0, 'byteStride'], 8))
variant('accessor_buffer_view_out_of_range.gltf', set_(['accessors', 1, 'bufferView'], 17))
variant('accessor_overrun.gltf', set_(['accessors', 0, 'byteOffset'], 4))
variant('accessor_count_overflow.gltf', seq(set_(['accessors', 0, 'count'], 4611686018427387904),
                                             set_(['accessors', 1, 'count'], 4611686018427387904)))
variant('accessor_component_type_unknown.gltf', set_(['accessors', 2, 'componentType'], 5130))
variant('accessor_normalized_float.gltf', set_(['accessors', 2, 'normalized'], True))

# --- attributes
variant('attribute_accessor_out_of_range.gltf', set_(['meshes', 0, 'primitives', 0, 'attributes', 'NORMAL'], 9))
variant('position_not_vec3.gltf', set_(['accessors', 0, 'type'], 'VEC2'))
variant('position_not_float.gltf', set_(['accessors', 0, 'componentType'], 5121))
variant('normal_not_float.gltf', seq(set_(['accessors', 1, 'componentType'], 5120), set_(['accessors', 1, 'normalized'], True)))
variant('texcoord_unnormalized_byte.gltf', set_(['accessors', 2, 'componentType'], 5121))
def tangent_vec3(d):
    d['meshes'][0]['primitives'][0]['attributes']['TANGENT'] = 1
variant('tangent_not_vec4.gltf', tangent_vec3)
variant('attribute_count_mismatch.gltf', set_(['accessors', 1, 'count'], 2))
variant('indices_signed.gltf', set_(['accessors', 3, 'componentType'], 5122))
variant('indices_not_scalar.gltf', seq(set_(['accessors', 3, 'type'], 'VEC3'), set_(['accessors', 3, 'count'], 1)))
variant('indices_out_of_range.gltf', lambda d: None, POS + NRM + UV + struct.pack('<3H', 0, 1, 7) + b'\0\0')
variant('position_not_finite.gltf', lambda d: None, f32(0, 0, 0, float('inf'), 0, 0, 0, 1, 0) + NRM + UV + IDX)
variant('normal_not_finite.gltf', lambda d: None, POS + f32(0, 0, 1, float('nan'), 0, 1, 0, 0, 1) + UV + IDX)
variant('primitive_mode_unknown.gltf', set_(['meshes', 0, 'primitives', 0, 'mode'], 9))
variant('primitive_material_out_of_range.gltf', set_(['meshes', 0, 'primitives', 0, 'material'], 3))

# --- node graph and scenes
variant('node_cycle_unreached.gltf', set_(['nodes'], [{'mesh': 0}, {'children': [2]}, {'children': [1]}]))
variant('node_two_parents.gltf', seq(set_(['nodes'], [{'children': [2]}, {'children': [2]}, {'mesh': 0}]),
                                     set_(['scenes', 0, 'nodes'], [0, 1])))
variant('node_own_child.gltf', set_(['nodes'], [{'mesh': 0, 'children': [0]}]))
variant('node_child_out_of_range.gltf', set_(['nodes'], [{'mesh': 0, 'children': [5]}]))
variant('node_mesh_out_of_range.gltf', set_(['nodes', 0, 'mesh'], 2))
variant('node_translation_wrong_length.gltf', set_(['nodes', 0, 'translation'], [1, 2]))
variant('node_too_deep.gltf', seq(set_(['nodes'], [{'children': [i + 1]} for i in range(1100)] + [{'mesh': 0}])))
variant('scene_node_out_of_range.gltf', set_(['scenes', 0, 'nodes'], [0, 3]))
variant('scene_root_has_parent.gltf', seq(set_(['nodes'], [{'children': [1]}, {'mesh': 0}]),
                                          set_(['scenes', 0, 'nodes'], [0, 1])))
variant('default_scene_out_of_range.gltf', set_(['scene'], 2))
variant('scene_without_mesh.gltf', set_(['nodes'], [{}]))
variant('points_only.gltf', set_(['meshes', 0, 'primitives', 0, 'mode'], 0))
variant('required_extension_unsupported.gltf', seq(set_(['extensionsUsed'], ['EXT_mesh_gpu_instancing']),
                                                   set_(['extensionsRequired'], ['EXT_mesh_gpu_instancing'])))
variant('camera_yfov_invalid.gltf', seq(set_(['cameras'], [{'type': 'perspective', 'perspective': {'yfov': 4.0, 'znear': 0.1}}]),
                                        set_(['nodes'], [{'mesh': 0, 'camera': 0}])))
variant('skin_joint_out_of_range.gltf', set_(['skins'], [{'joints': [0, 8]}]))
variant('animation_target_out_of_range.gltf', set_(['animations'], [
    {'channels': [{'sampler': 0, 'target': {'node': 6, 'path': 'translation'}}],
     'samplers': [{'input': 0, 'output': 0}]}]))

# --- materials, textures, images
def textured(image, extra=None):
    def edit(d):
        d['meshes'][0]['primitives'][0]['material'] = 0
        d['materials'] = [{'pbrMetallicRoughness': {'baseColorTexture': {'index': 0}}}]
        d['textures'] = [{'source': 0}]
        d['images'] = [image]
        if extra: extra(d)
    return edit
PNG4 = png(4, 4, b'\xff\x80\x00' * 4)
variant('texture_ok.gltf', textured({'uri': data_uri(PNG4, 'image/png')}))
variant('material_texture_out_of_range.gltf', textured({'uri': data_uri(PNG4, 'image/png')},
        set_(['materials', 0, 'pbrMetallicRoughness', 'baseColorTexture', 'index'], 4)))
variant('texture_source_out_of_range.gltf', textured({'uri': data_uri(PNG4, 'image/png')}, set_(['textures', 0, 'source'], 3)))
variant('texture_sampler_out_of_range.gltf', textured({'uri': data_uri(PNG4, 'image/png')}, set_(['textures', 0, 'sampler'], 0)))
def image_view(d):
    d['bufferViews'].append({'buffer': 0, 'byteOffset': 100, 'byteLength': 4})
variant('image_not_an_image.gltf', textured({'bufferView': 4, 'mimeType': 'image/png'}, image_view))
def image_view_over(d):
    d['bufferViews'].append({'buffer': 0, 'byteOffset': 64, 'byteLength': 4000})
variant('image_buffer_view_overrun.gltf', textured({'bufferView': 4, 'mimeType': 'image/png'}, image_view_over))
variant('image_uri_dotdot.gltf', textured({'uri': '../hostile/texture.png'}))
with open(os.path.join(OUT, 'texture.png'), 'wb') as f: f.write(PNG4)
# A JPEG whose Huffman table claims more codes than it holds, as the second image of a GLB:
# stb_image's stbi__build_huffman read past its table on such a file; libjpeg-turbo refuses
# it in the header read. Cut from the fuzz seed fuzz/seeds/image/baseline444.jpg.
def bad_huffman_glb():
    jpg = bytearray(open(os.path.join(os.path.dirname(__file__), '..', '..', 'fuzz', 'seeds', 'image',
                                      'baseline444.jpg'), 'rb').read())
    at = jpg.index(b'\xff\xc4')
    jpg[at + 5:at + 21] = b'\xff' * 16
    d = base(b'')
    blob = BIN + PNG4 + b'\0' * (-len(PNG4) % 4)
    off = len(blob)
    blob += bytes(jpg) + b'\0' * (-len(jpg) % 4)
    del d['buffers'][0]['uri']
    d['buffers'][0]['byteLength'] = len(blob)
    d['bufferViews'] += [{'buffer': 0, 'byteOffset': len(BIN), 'byteLength': len(PNG4)},
                         {'buffer': 0, 'byteOffset': off, 'byteLength': len(jpg)}]
    d['meshes'][0]['primitives'][0]['material'] = 0
    d['materials'] = [{'pbrMetallicRoughness': {'baseColorTexture': {'index': 1}}}]
    d['textures'] = [{'source': 0}, {'source': 1}]
    d['images'] = [{'bufferView': 4, 'mimeType': 'image/png'}, {'bufferView': 5, 'mimeType': 'image/jpeg'}]
    j = json.dumps(d, separators=(',', ':')).encode()
    with open(os.path.join(OUT, 'image_jpeg_bad_huffman.glb'), 'wb') as f:
        f.write(glb(j, blob))
bad_huffman_glb()
# A fuzz finding (fuzz/run_fuzz.sh image), committed as found: an 8 x 8 PNG whose zTXt
# chunk claims 2 GB that the file does not have; libpng 1.6 allocated the claim.
variant('image_png_chunk_claims_2gb.gltf', textured({'uri': 'png_ztxt_claims_2gb.png'}))
variant('image_too_many_pixels.gltf', textured({'uri': data_uri(png(10000, 9000), 'image/png')}))
def unused_broken(d):
    d['images'] = [{'uri': data_uri(b'not an image at all', 'image/png')}]
variant('image_unused_broken.gltf', unused_broken)  # a warning: renders
variant('normal_zero_length.gltf', lambda d: None, POS + f32(0, 0, 0, 0, 0, 1, 0, 0, 1) + UV + IDX)  # a warning

# --- EXT_lights_image_based (conventions.md)
def ibl(light_edit=None, scene_light=0):
    def edit(d):
        faces = [{'uri': data_uri(png(4, 4, bytes([40 * i, 0, 0]) * 4), 'image/png')} for i in range(6)]
        d['images'] = faces
        d['extensionsUsed'] = ['EXT_lights_image_based']
        light = {'intensity': 1.0, 'rotation': [0, 0, 0, 1], 'specularImageSize': 4,
                 'specularImages': [[0, 1, 2, 3, 4, 5]]}
        if light_edit: light_edit(light)
        d['extensions'] = {'EXT_lights_image_based': {'lights': [light]}}
        d['scenes'][0]['extensions'] = {'EXT_lights_image_based': {'light': scene_light}}
    return edit
variant('ibl_ok.gltf', ibl())
variant('ibl_light_out_of_range.gltf', ibl(scene_light=2))
variant('ibl_rotation_zero.gltf', ibl(lambda l: l.update(rotation=[0, 0, 0, 0])))
variant('ibl_intensity_negative.gltf', ibl(lambda l: l.update(intensity=-1)))
variant('ibl_size_not_power_of_two.gltf', ibl(lambda l: l.update(specularImageSize=6)))
variant('ibl_face_index_out_of_range.gltf', ibl(lambda l: l.update(specularImages=[[0, 1, 2, 3, 4, 9]])))
variant('ibl_face_count_wrong.gltf', ibl(lambda l: l.update(specularImages=[[0, 1, 2, 3, 4]])))
variant('ibl_face_size_mismatch.gltf', ibl(lambda l: l.update(specularImageSize=8)))
variant('ibl_irradiance_wrong_shape.gltf', ibl(lambda l: l.update(irradianceCoefficients=[[0, 0, 0]] * 8)))
variant('ibl_rotation_not_unit.gltf', ibl(lambda l: l.update(rotation=[0, 0, 0, 2])))  # a warning
print('wrote', len(os.listdir(OUT)), 'entries to', OUT)
