// Renderer-neutral scene description: plain values with int indices.
// No GL, no tinygltf and no image-library types appear here.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace gp {

// A decoded image, top row first (glTF rule: texture coordinate (0,0) is the
// first row). Exactly one of `pixels8` / `pixelsf` is filled.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;  // 1..4
  bool srgb = false;  // LDR colour data (sampled as an sRGB texture)
  int level = 0;  // times halved at decode (LoadOptions::image_levels): mip level of the file's image
  // The channels kept are the file's [first_channel, first_channel + channels): the loader
  // leaves out of an RGB(A) image the channels no material reads (an occlusion map keeps red,
  // a metallicRoughness map green and blue); the renderer puts them back in place.
  int first_channel = 0;
  std::vector<uint8_t> pixels8;  // width * height * channels, LDR
  std::vector<float> pixelsf;  // width * height * channels, linear HDR
  bool isFloat() const { return !pixelsf.empty(); }
  // An 8-bit image of these texels; a float one of `channels` zeros a texel.
  static Image eightBit(int w, int h, int ch, std::vector<uint8_t> px) {
    Image img;
    img.width = w, img.height = h, img.channels = ch;
    img.pixels8 = std::move(px);
    return img;
  }
  static Image floats(int w, int h, int ch) {
    Image img;
    img.width = w, img.height = h, img.channels = ch;
    img.pixelsf.assign(size_t(w) * size_t(h) * size_t(ch), 0.0f);
    return img;
  }
};

enum class TangentFrameRequest { Auto,
                                 Worksheet,
                                 Uv,
                                 Gltf };

// --shading (docs/pbr.md): Worksheet is the worksheet's path (Parts 1-4); Pbr is the glTF
// metallic-roughness model lit by the environment; Auto chooses per material (worksheet for a
// perfect mirror or extras.tangentFrame = "worksheet", pbr otherwise: worksheetMaterial).
// The front ends turn Auto into Worksheet when --part is given explicitly.
enum class Shading { Auto,
                     Worksheet,
                     Pbr };

struct Sampler {
  int min_filter = 0x2703;  // GL_LINEAR_MIPMAP_LINEAR
  int mag_filter = 0x2601;  // GL_LINEAR
  int wrap_s = 0x2901;  // GL_REPEAT
  int wrap_t = 0x2901;
  bool operator==(const Sampler&) const = default;
};

struct TextureRef {
  int image = -1;  // index into Scene::images, -1 = none
  int texcoord = 0;  // 0 or 1: TEXCOORD_0 / TEXCOORD_1 (KHR_texture_transform's texCoord applied)
  Sampler sampler;
  // KHR_texture_transform as one matrix, uv' = (uv_transform * vec3(uv, 1)).xy: T * R * S.
  glm::mat3 uv_transform{1.0f};
  bool has_uv_transform = false;
  bool present() const { return image >= 0; }
};

// Whether two texture references read texel coordinates alike: the same texture coordinate
// set and KHR_texture_transform (an ORM image read once, a map packed into another's alpha).
inline bool readAlike(const TextureRef& a, const TextureRef& b) {
  return a.texcoord == b.texcoord && a.has_uv_transform == b.has_uv_transform &&
         (!a.has_uv_transform || a.uv_transform == b.uv_transform);
}

enum class AlphaMode { Opaque,
                       Mask,
                       Blend };

struct Material {
  std::string name;
  glm::vec4 base_color_factor{1.0f};
  TextureRef base_color_texture;
  TextureRef normal_texture;
  float normal_scale = 1.0f;
  float metallic_factor = 1.0f;
  float roughness_factor = 1.0f;
  // The rest of glTF's metallic-roughness model, read by --shading pbr (docs/pbr.md).
  TextureRef metallic_roughness_texture;  // blue = metal, green = roughness (linear)
  TextureRef occlusion_texture;  // red (linear)
  float occlusion_strength = 1.0f;
  TextureRef emissive_texture;  // sRGB
  glm::vec3 emissive_factor{0.0f};
  float emissive_strength = 1.0f;  // KHR_materials_emissive_strength
  // extras.tangentFrame of the material ("worksheet" selects rotate_to_normal).
  TangentFrameRequest tangent_frame = TangentFrameRequest::Auto;
  bool double_sided = false;  // false: back faces culled; true: drawn, normal toward the eye
  AlphaMode alpha_mode = AlphaMode::Opaque;
  float alpha_cutoff = 0.5f;  // MASK: fragments with alpha below it are discarded
  bool unlit = false;  // KHR_materials_unlit: the base colour as is
};

// --shading auto's rule (docs/pbr.md): a material the worksheet path renders as its author
// meant it: a perfect mirror (metallic 1, roughness 0, no metallicRoughness texture) or one
// that asks for the worksheet by extras.tangentFrame = "worksheet". No material (glTF's
// default material: metallic 1, roughness 1) is not one.
inline bool worksheetMaterial(float metallic, float roughness, bool metallic_roughness_texture,
                              TangentFrameRequest extras_tangent_frame) {
  return (metallic == 1.0f && roughness == 0.0f && !metallic_roughness_texture) ||
         extras_tangent_frame == TangentFrameRequest::Worksheet;
}
inline bool worksheetMaterial(const Material* m) {
  return m && worksheetMaterial(m->metallic_factor, m->roughness_factor, m->metallic_roughness_texture.present(),
                                m->tangent_frame);
}

// Whether a material is shaded by the pbr model under `shading` at `part` (pbr shades
// Parts 3 and 4; Parts 1 and 2 are unshaded).
inline bool pbrShaded(const Material* m, Shading shading, int part) {
  if (part < 3 || shading == Shading::Worksheet) return false;
  return shading == Shading::Pbr || !worksheetMaterial(m);
}

// The run of channels the materials read of image `image`: base colour, normal and emissive
// maps all four, metallicRoughness green (roughness) and blue (metal), occlusion red; all
// four for an image no material names. The loader keeps just these of an RGB(A) image
// (Image::first_channel), `info` prints them; one rule for both.
struct ChannelRun {
  int first = 0, count = 4;
};
inline ChannelRun channelsRead(const std::vector<Material>& materials, int image) {
  unsigned bits = 0;
  auto mark = [&](const TextureRef& t, unsigned b) {
    if (t.image == image) bits |= b;
  };
  for (const Material& m : materials) {
    mark(m.base_color_texture, 15u);
    mark(m.normal_texture, 15u);
    mark(m.emissive_texture, 15u);
    mark(m.metallic_roughness_texture, 6u);
    mark(m.occlusion_texture, 1u);
  }
  if (bits == 0) return {};
  const int first = __builtin_ctz(bits), last = 31 - __builtin_clz(bits);
  return {first, last - first + 1};
}

// What the loader keeps of an image of `channels` channels that the materials read `run` of:
// the run of an RGB(A) image, all of a grey one (Image::first_channel, channels).
inline ChannelRun keptChannels(int channels, const ChannelRun& run) {
  if (channels < 3 || (run.first == 0 && run.count >= channels)) return {0, channels};
  return {run.first, run.count < channels - run.first ? run.count : channels - run.first};
}

// One drawable primitive, already expanded to triangles, attributes as float.
struct Primitive {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // same count as positions
  std::vector<glm::vec2> texcoords0;  // empty when absent
  std::vector<glm::vec2> texcoords1;  // TEXCOORD_1; empty when absent
  std::vector<glm::vec4> tangents;  // empty when absent (xyz, w = handedness)
  std::vector<glm::vec4> colors0;  // COLOR_0 as linear RGBA (a VEC3 gets alpha 1); empty when absent
  // Tangents generated from POSITION, NORMAL and TEXCOORD_0 (loader/gltf/tangents.h), the Uv
  // frame; filled when the primitive has TEXCOORD_0 and its material a normal map.
  std::vector<glm::vec4> uv_tangents;
  std::vector<uint32_t> indices;  // triangle list
  int material = -1;  // -1 = default material
  std::string path;  // glTF path, e.g. "meshes[0].primitives[0]"
  bool hasTexcoords() const { return !texcoords0.empty(); }
  // Whether TEXCOORD_<set> (0 or 1) is present.
  bool hasTexcoordSet(int set) const { return set == 0 ? !texcoords0.empty() : set == 1 && !texcoords1.empty(); }
  bool hasTangents() const { return !tangents.empty(); }
  bool hasColors() const { return !colors0.empty(); }
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
};

struct Camera {
  enum class Type { Perspective,
                    Orthographic };
  Type type = Type::Perspective;
  std::string name;
  double yfov = 0.7853981633974483;  // radians
  double aspect_ratio = 0.0;  // 0 = not given
  double znear = 0.1;
  double zfar = 0.0;  // 0 = infinite (glTF zfar absent)
  double xmag = 1.0, ymag = 1.0;  // orthographic half extents
};

// A mesh placed in the world by its node.
struct MeshInstance {
  int mesh = -1;
  int node = -1;
  glm::dmat4 world{1.0};
};

// A camera posed by the first node that uses it.
struct CameraInstance {
  int camera = -1;
  int node = -1;
  glm::dmat4 world{1.0};
};

// Environment cube map (EXT_lights_image_based mip 0 or --env DIR).
struct Environment {
  std::array<Image, 6> faces;  // GL face slots +X, -X, +Y, -Y, +Z, -Z
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // (w, x, y, z)
  float intensity = 1.0f;
  std::string source;  // where it came from, for messages
  // Prefiltered levels for rough metals (--roughness; docs/environments.md): level i serves
  // roughness i / (levels - 1), each half the size of the one before, linear float RGB.
  // The light's own specularImages when it has mips, else filled by prefilterEnvironment.
  std::vector<std::array<Image, 6>> rough_levels;
  // Irradiance E(n) as 9 SH coefficients (conventions.md: Ramamoorthi-Hanrahan order, the
  // cube's frame, before `intensity`, which the renderer applies as to the faces): the light's
  // irradianceCoefficients as written, else projected from the faces when pbr needs them
  // (viewer/plan/environment_prep.h).
  std::optional<std::array<glm::dvec3, 9>> irradiance_sh;
  // Set for an --env kept by an EnvironmentCache (loader/environment/env_cache.h): the same key is the
  // same environment, which the renderer then keeps uploaded.
  std::string key;
};

enum class EnvKind { BuiltIn,
                     Cube,
                     None };

// One object a compression extension decoded (for `info`): the extension, the glTF path
// of the compressed object, the bytes it takes in the file and the bytes it decodes to.
struct DecodedStream {
  std::string extension;
  std::string path;
  uint64_t compressed_bytes = 0;
  uint64_t decoded_bytes = 0;
};

struct Scene {
  std::string file;  // the path the scene was read from
  std::vector<Image> images;  // decoded only where used; others stay empty
  // Width and height of every image from its header (probed, decoded or not); 0x0 when unreadable.
  std::vector<std::pair<int, int>> image_sizes;
  // Each image's channels as its header gives them (after a decode's conversions: 1 grey,
  // 2 grey+alpha, 3 RGB, 4 RGBA) and whether it decodes to float; 0 channels when unreadable.
  struct ImageHeader {
    int channels = 0;
    bool is_float = false;
    bool idct_scaled = false;  // ImageProbe::idct_scaled: how a reduced decode rounds its sides
  };
  std::vector<ImageHeader> image_headers;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Camera> cameras;
  std::vector<MeshInstance> instances;  // of the chosen glTF scene
  std::vector<CameraInstance> camera_instances;  // of the chosen scene, by camera order of first use
  EnvKind env_kind = EnvKind::BuiltIn;
  std::optional<Environment> environment;  // set when env_kind == Cube
  std::vector<std::string> extensions_used;
  std::vector<std::string> extensions_required;
  std::vector<std::string> warnings;
  std::vector<DecodedStream> decoded_streams;  // meshopt bufferViews, Draco primitives, WebP images
  int decoded_images = 0;
  // Of the file as a whole (for `info`): the chosen glTF scene (-1 = none, root nodes used)
  // and the file's node and texture counts.
  int scene_index = -1;
  int file_nodes = 0;
  int file_textures = 0;
  double decode_ms = 0.0;  // wall time the loader spent decoding images (--timings image_decode)
};

// World-space bounds of the transformed vertex positions: their box, and the sphere about
// the box's centre that reaches the farthest vertex.
struct BoundingSphere {
  glm::dvec3 min{0.0}, max{0.0};  // the world-space box of the drawn vertices
  glm::dvec3 center{0.0};  // the box's centre
  double radius = 0.0;
  bool empty = true;
};
BoundingSphere worldBoundingSphere(const Scene& scene);

}  // namespace gp
