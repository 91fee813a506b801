#include "plan/plan.h"

#include "image/mipmaps.h"

namespace gp {

const char* textureFormatName(TextureFormat f) {
  switch (f) {
    case TextureFormat::R8: return "R8";
    case TextureFormat::RG8: return "RG8";
    case TextureFormat::RGB8: return "RGB8";
    case TextureFormat::RGBA8: return "RGBA8";
    case TextureFormat::SRGB8: return "SRGB8";
    case TextureFormat::SRGB8_ALPHA8: return "SRGB8_ALPHA8";
    case TextureFormat::RGB16F: return "RGB16F";
    case TextureFormat::RGBA16F: return "RGBA16F";
    case TextureFormat::Unknown: break;
  }
  return "unknown";
}

TextureFormat textureFormatFor(int channels, bool is_float, bool srgb) {
  if (channels < 1 || channels > 4) return TextureFormat::Unknown;
  if (is_float) return channels == 4 ? TextureFormat::RGBA16F : TextureFormat::RGB16F;
  // A grey sRGB image reads as grey in R, G and B (the renderer's swizzle).
  if (srgb) return channels == 4 ? TextureFormat::SRGB8_ALPHA8 : TextureFormat::SRGB8;
  static const TextureFormat kLinear[4] = {TextureFormat::R8, TextureFormat::RG8, TextureFormat::RGB8,
                                           TextureFormat::RGBA8};
  return kLinear[channels - 1];
}

int uploadedChannels(int channels, bool is_float, const ChannelRun& run) {
  return uploadChannels(keptChannels(channels, run).count, is_float);
}

const TexturePlan* ScenePlan::texture(int image) const {
  for (const TexturePlan& t : textures)
    if (t.image == image) return &t;
  return nullptr;
}

ScenePlan planFor(const Scene& scene, const RenderSettings& settings, bool rough_environment) {
  ScenePlan plan;
  plan.environment = environmentNeeds(scene, settings);
  plan.background_pass = backgroundPass(scene.env_kind, settings);
  if (plan.background_pass) plan.background_key = backgroundShaderKey(scene.env_kind, settings);
  auto want = [&](const TextureRef& ref, bool srgb, bool normal_map) {
    if (plan.texture(ref.image)) return;  // the first use decides, as the texture is keyed by image
    TexturePlan t;
    t.image = ref.image;
    t.srgb = srgb;
    t.normal_map = normal_map;
    t.sampler = ref.sampler;
    t.mipmaps = ref.sampler.min_filter != 0x2600 && ref.sampler.min_filter != 0x2601;  // NEAREST, LINEAR
    if (size_t(ref.image) < scene.image_headers.size()) {
      const Scene::ImageHeader& h = scene.image_headers[size_t(ref.image)];
      t.format = textureFormatFor(uploadedChannels(h.channels, h.is_float, channelsRead(scene.materials, ref.image)),
                                  h.is_float, srgb);
    }
    plan.textures.push_back(t);
  };
  for (size_t mi = 0; mi < scene.meshes.size(); ++mi)
    for (size_t pi = 0; pi < scene.meshes[mi].primitives.size(); ++pi) {
      const Primitive& prim = scene.meshes[mi].primitives[pi];
      const Material* mat = prim.material >= 0 ? &scene.materials[size_t(prim.material)] : nullptr;
      PrimitivePlan p;
      p.mesh = int(mi);
      p.primitive = int(pi);
      p.key = primitiveShaderKey(prim, mat, scene.env_kind, settings, rough_environment);
      p.tangent_frame = settings.part >= 4 ? tangentFrameFor(prim, mat, settings.tangent_frame) : TangentFrame::None;
      p.generate_tangents = p.key.tangent_attribute && p.tangent_frame == TangentFrame::Uv && prim.uv_tangents.empty();
      if (p.key.normal_map) want(mat->normal_texture, false, true);
      if (p.key.base_color_map) want(mat->base_color_texture, true, false);
      if (p.key.metallic_roughness_map) want(mat->metallic_roughness_texture, false, false);
      if (p.key.occlusion_map) want(mat->occlusion_texture, false, false);
      if (p.key.emissive_map) want(mat->emissive_texture, true, false);
      plan.primitives.push_back(p);
    }
  return plan;
}

}  // namespace gp
