#include "plan/plan.h"

#include <algorithm>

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

int packedChannel(const Scene& scene, const AlphaSource& a) {
  const size_t i = size_t(a.image);
  if (a.image < 0 || i >= scene.images.size() || i >= scene.image_headers.size()) return -1;
  const Image& img = scene.images[i];
  const int c = scene.image_headers[i].channels < 3 ? 0 : a.component - img.first_channel;
  return c >= 0 && c < img.channels ? c : -1;
}

std::vector<int> ScenePlan::carriers(int image) const {
  std::vector<int> out;
  for (const TexturePlan& t : textures)
    if (t.alpha.image == image) out.push_back(t.image);
  return out;
}

namespace {

// The texture reference of a host map.
const TextureRef& hostRef(const Material& m, AlphaHost h) {
  return h == AlphaHost::Normal ? m.normal_texture : h == AlphaHost::Emissive ? m.emissive_texture : m.base_color_texture;
}

// planFor's packing (plan.h) of one primitive's key: which scalar maps move into which host's
// alpha. `uses`: how many texture references of all the materials name each image.
void packIntoAlpha(const Scene& scene, const Material& mat, const std::vector<int>& uses, ShaderKey* k) {
  auto alone = [&](const TextureRef& t) {
    const size_t i = size_t(t.image);
    return i < uses.size() && uses[i] == 1 && i < scene.image_headers.size() && i < scene.image_sizes.size() &&
           !scene.image_headers[i].is_float && scene.image_headers[i].channels > 0;
  };
  auto same = [&](const TextureRef& a, const TextureRef& b) {
    // Of one size, and reduced the same way (so of one size at the level the loader decodes).
    const size_t i = size_t(a.image), j = size_t(b.image);
    return scene.image_sizes[i] == scene.image_sizes[j] &&
           scene.image_headers[i].idct_scaled == scene.image_headers[j].idct_scaled && readAlike(a, b) &&
           a.sampler == b.sampler;
  };
  // The hosts: maps this variant reads whose alpha nothing reads (an opaque base colour).
  std::vector<AlphaHost> hosts;
  if (k->normal_map) hosts.push_back(AlphaHost::Normal);
  if (k->emissive_map) hosts.push_back(AlphaHost::Emissive);
  if (k->base_color_map && k->alpha_mode == AlphaMode::Opaque) hosts.push_back(AlphaHost::BaseColor);
  std::erase_if(hosts, [&](AlphaHost h) {
    const TextureRef& t = hostRef(mat, h);
    return !alone(t) || scene.image_headers[size_t(t.image)].channels < 3;
  });
  auto take = [&](const TextureRef& guest) {
    for (auto it = hosts.begin(); it != hosts.end(); ++it)
      if (same(hostRef(mat, *it), guest)) {
        const AlphaHost h = *it;
        hosts.erase(it);
        return h;
      }
    return AlphaHost::Own;
  };
  const TextureRef& mr = mat.metallic_roughness_texture;
  if (k->metallic_roughness_map && alone(mr) &&
      std::count_if(hosts.begin(), hosts.end(), [&](AlphaHost h) { return same(hostRef(mat, h), mr); }) >= 2) {
    k->roughness_host = take(mr);
    k->metal_host = take(mr);
    k->metallic_roughness_map = k->metallic_roughness_uv1 = k->metallic_roughness_uv_transform = false;
  }
  const TextureRef& occ = mat.occlusion_texture;
  if (k->occlusion_map && !k->occlusion_from_mr && alone(occ)) {
    k->occlusion_host = take(occ);
    if (k->occlusion_host != AlphaHost::Own) k->occlusion_uv1 = k->occlusion_uv_transform = false;
  }
}

}  // namespace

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
  auto want = [&](const TextureRef& ref, bool srgb, bool normal_map) -> TexturePlan* {
    for (TexturePlan& t : plan.textures)
      if (t.image == ref.image) return &t;  // the first use decides, as the texture is keyed by image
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
    return &plan.textures.back();
  };
  std::vector<int> uses(scene.image_sizes.size(), 0);
  for (const Material& m : scene.materials)
    for (const TextureRef* t : {&m.base_color_texture, &m.normal_texture, &m.metallic_roughness_texture,
                                &m.occlusion_texture, &m.emissive_texture})
      if (t->present() && size_t(t->image) < uses.size()) ++uses[size_t(t->image)];
  for (size_t mi = 0; mi < scene.meshes.size(); ++mi)
    for (size_t pi = 0; pi < scene.meshes[mi].primitives.size(); ++pi) {
      const Primitive& prim = scene.meshes[mi].primitives[pi];
      const Material* mat = prim.material >= 0 ? &scene.materials[size_t(prim.material)] : nullptr;
      PrimitivePlan p;
      p.mesh = int(mi);
      p.primitive = int(pi);
      p.key = primitiveShaderKey(prim, mat, scene.env_kind, settings, rough_environment);
      if (p.key.pbr && mat) packIntoAlpha(scene, *mat, uses, &p.key);
      p.tangent_frame = settings.part >= 4 ? tangentFrameFor(prim, mat, settings.tangent_frame) : TangentFrame::None;
      p.generate_tangents = p.key.tangent_attribute && p.tangent_frame == TangentFrame::Uv && prim.uv_tangents.empty();
      if (p.key.normal_map) want(mat->normal_texture, false, true);
      if (p.key.base_color_map) want(mat->base_color_texture, true, false);
      if (p.key.metallic_roughness_map) want(mat->metallic_roughness_texture, false, false);
      if (p.key.occlusion_map && p.key.occlusion_host == AlphaHost::Own) want(mat->occlusion_texture, false, false);
      if (p.key.emissive_map) want(mat->emissive_texture, true, false);
      // A packed map: its channel is the host texture's alpha (and that texture has four channels).
      auto carry = [&](AlphaHost h, const TextureRef& guest, int component) {
        if (h == AlphaHost::Own) return;
        TexturePlan* t = want(hostRef(*mat, h), h != AlphaHost::Normal, h == AlphaHost::Normal);
        t->alpha = {guest.image, component};
        if (t->format != TextureFormat::Unknown) t->format = textureFormatFor(4, false, t->srgb);
      };
      if (mat) {
        carry(p.key.roughness_host, mat->metallic_roughness_texture, 1);
        carry(p.key.metal_host, mat->metallic_roughness_texture, 2);
        carry(p.key.occlusion_host, mat->occlusion_texture, 0);
      }
      plan.primitives.push_back(p);
    }
  return plan;
}

}  // namespace gp
