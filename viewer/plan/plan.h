// The plan of a picture (docs/architecture.md): from a scene and its render settings, what
// is drawn with which variant, which textures are uploaded in which format, which tangents
// are generated, what the variants read of the environment and whether the background pass
// runs. Decided here once: the renderer uploads and compiles what the plan lists, `info`
// prints it, the window plans again on a key. GL-free (the formats are the plan's own enum).
#pragma once

#include <vector>

#include "plan/settings.h"
#include "scene.h"

namespace gp {

// A texture's storage, named as its GL internal format (the renderer maps each to its GL
// enum). Unknown: the image's header was not read (a scene built in memory without one).
enum class TextureFormat { Unknown,
                           R8,
                           RG8,
                           RGB8,
                           RGBA8,
                           SRGB8,
                           SRGB8_ALPHA8,
                           RGB16F,
                           RGBA16F };
const char* textureFormatName(TextureFormat f);

// The format of a texture whose uploaded level has `channels` channels (8-bit, or float).
TextureFormat textureFormatFor(int channels, bool is_float, bool srgb);

// The channels uploaded of an image whose header gives `channels`: the run the materials read
// of an RGB(A) image (channelsRead, keptChannels: the loader keeps just those), then
// loader/image/mipmaps.h's uploadChannels (an 8-bit RGB level widened to RGBA).
int uploadedChannels(int channels, bool is_float, const ChannelRun& run);

struct PrimitivePlan {
  int mesh = 0, primitive = 0;  // Scene::meshes[mesh].primitives[primitive]
  ShaderKey key;  // the full variant (primitiveShaderKey)
  TangentFrame tangent_frame = TangentFrame::None;  // of the normal map (Part 4), else None
  // The TANGENT attribute read is made from texture coordinates (the uv frame, the file's
  // uv_tangents absent): by the renderer, from the set the normal map reads.
  bool generate_tangents = false;
};

// The image channel a texture's alpha is made of, texel for texel, in place of its own (the
// packing of planFor): `component` of image `image` as glTF reads it (0 red: occlusion;
// 1 green: roughness; 2 blue: metal). image -1: the texture's own alpha.
struct AlphaSource {
  int image = -1;
  int component = 0;
  bool operator==(const AlphaSource&) const = default;
};

// The channel of the decoded texels of `a.image` (Scene::images, the run the loader kept of it)
// that holds glTF's component `a.component`: a grey image's first, else its place in the run;
// -1 where the image holds no such channel.
int packedChannel(const Scene& scene, const AlphaSource& a);

struct TexturePlan {
  int image = -1;
  bool srgb = false;  // sampled as sRGB (base colour, emissive)
  bool normal_map = false;  // its levels renormalised (MipFilter::NormalMap)
  Sampler sampler;  // of its first use: the texture is keyed by image
  bool mipmaps = false;  // levels below 0 are made (a mipmapped min filter)
  TextureFormat format = TextureFormat::Unknown;  // from the header (Scene::image_headers)
  AlphaSource alpha;  // what its alpha carries (a packed scalar map), else its own
};

struct ScenePlan {
  std::vector<PrimitivePlan> primitives;  // mesh by mesh, primitive by primitive
  std::vector<TexturePlan> textures;  // each image once, in the order of first use
  EnvironmentNeeds environment;
  bool background_pass = false;
  ShaderKey background_key;  // the background quad's variant (when background_pass)
  // The plan of image `image` among textures, nullptr when no variant samples it.
  const TexturePlan* texture(int image) const;
  // The images whose texture's alpha carries image `image` (packed), in texture order.
  std::vector<int> carriers(int image) const;
};

// `rough_environment`: the prefiltered cube is there to read (roughEnvironment, or what the
// renderer uploaded).
// Packing (docs/pbr.md, "Reads"): a pbr material's roughness and metal (both into two hosts,
// or neither) and its occlusion (one host) are read from the alpha of its normal, emissive
// or (opaque) base colour map's texture, that map's RGB unchanged, where the two images have
// the same size, texture coordinate set, transform and sampler, are 8-bit, reduce alike (both
// JPEG or neither: Scene::ImageHeader::idct_scaled), the host has three
// or four channels and each image is named by that one texture reference alone: the same
// texels at every level, one texture read and one upload fewer each.
ScenePlan planFor(const Scene& scene, const RenderSettings& settings, bool rough_environment);

}  // namespace gp
