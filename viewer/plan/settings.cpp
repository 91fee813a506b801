#include "settings.h"

namespace gp {

TangentFrame tangentFrameFor(const Primitive& prim, const Material* mat, TangentFrameRequest req) {
  if (!mat || !mat->normal_texture.present() || !prim.hasTexcoordSet(mat->normal_texture.texcoord))
    return TangentFrame::None;
  if (req == TangentFrameRequest::Auto) req = mat->tangent_frame;
  switch (req) {
    case TangentFrameRequest::Worksheet: return TangentFrame::Worksheet;
    case TangentFrameRequest::Gltf: return prim.hasTangents() ? TangentFrame::Gltf : TangentFrame::Uv;
    case TangentFrameRequest::Uv: return TangentFrame::Uv;
    case TangentFrameRequest::Auto: break;
  }
  return prim.hasTangents() ? TangentFrame::Gltf : TangentFrame::Uv;
}

ShaderKey shaderKeyFor(const Primitive& prim, const Material* mat, EnvKind env, int part,
                       TangentFrameRequest req, Shading shading) {
  ShaderKey k;
  k.env = env;
  const TangentFrame frame = part >= 4 ? tangentFrameFor(prim, mat, req) : TangentFrame::None;
  k.normal_map = frame != TangentFrame::None;
  k.tangent_worksheet = frame == TangentFrame::Worksheet;
  // The per-vertex frames read a tangent attribute: TANGENT for Gltf, the generated UV
  // tangents for Uv (Primitive::uv_tangents, or generated at upload when the loader left none).
  k.tangent_attribute = frame == TangentFrame::Gltf || frame == TangentFrame::Uv;
  k.base_color_map = part >= 3 && mat && mat->base_color_texture.present() &&
                     prim.hasTexcoordSet(mat->base_color_texture.texcoord);
  k.base_color_uv1 = k.base_color_map && mat->base_color_texture.texcoord == 1;
  k.normal_uv1 = k.normal_map && mat->normal_texture.texcoord == 1;
  k.base_color_uv_transform = k.base_color_map && mat->base_color_texture.has_uv_transform;
  k.normal_uv_transform = k.normal_map && mat->normal_texture.has_uv_transform;
  k.texcoord = (k.normal_map && !k.normal_uv1) || (k.base_color_map && !k.base_color_uv1);
  k.texcoord1 = k.normal_uv1 || k.base_color_uv1;
  k.double_sided = mat && mat->double_sided;
  // pbrShaded: Parts 3 and 4 only; the worksheet path reads none of these.
  k.pbr = pbrShaded(mat, shading, part);
  // KHR_materials_unlit reads the base colour (and COLOR_0) alone: none of the maps below.
  const bool lit = !(mat && mat->unlit);
  k.vertex_color = k.pbr && prim.hasColors();
  if (k.pbr && lit) {
    auto usable = [&](const TextureRef& t) { return t.present() && prim.hasTexcoordSet(t.texcoord); };
    k.metallic_roughness_map = mat && usable(mat->metallic_roughness_texture);
    k.metallic_roughness_uv1 = k.metallic_roughness_map && mat->metallic_roughness_texture.texcoord == 1;
    k.metallic_roughness_uv_transform = k.metallic_roughness_map && mat->metallic_roughness_texture.has_uv_transform;
    k.occlusion_map = mat && mat->occlusion_strength != 0.0f && usable(mat->occlusion_texture);
    k.occlusion_uv1 = k.occlusion_map && mat->occlusion_texture.texcoord == 1;
    k.occlusion_uv_transform = k.occlusion_map && mat->occlusion_texture.has_uv_transform;
    if (k.occlusion_map && k.metallic_roughness_map) {  // both imply a material
      const TextureRef &o = mat->occlusion_texture, &m = mat->metallic_roughness_texture;
      k.occlusion_from_mr = o.image == m.image && readAlike(o, m);
    }
    if (k.occlusion_from_mr) k.occlusion_uv1 = k.occlusion_uv_transform = false;  // the metallicRoughness read's
    const glm::vec3 e = mat ? mat->emissive_factor * mat->emissive_strength : glm::vec3(0.0f);
    k.emissive = e.x > 0.0f || e.y > 0.0f || e.z > 0.0f;
    k.emissive_map = k.emissive && usable(mat->emissive_texture);
    k.emissive_uv1 = k.emissive_map && mat->emissive_texture.texcoord == 1;
    k.emissive_uv_transform = k.emissive_map && mat->emissive_texture.has_uv_transform;
    k.texcoord = k.texcoord || (k.metallic_roughness_map && !k.metallic_roughness_uv1) ||
                 (k.occlusion_map && !k.occlusion_uv1) || (k.emissive_map && !k.emissive_uv1);
    k.texcoord1 = k.texcoord1 || k.metallic_roughness_uv1 || k.occlusion_uv1 || k.emissive_uv1;
  }
  // The material's alpha and unlit flag act where the material's colour is read (Parts 3, 4).
  k.alpha_mode = part >= 3 && mat ? mat->alpha_mode : AlphaMode::Opaque;
  k.unlit = part >= 3 && mat && mat->unlit;
  return k;
}

ShaderKey backgroundKey(EnvKind env) {
  ShaderKey k;
  k.env = env;
  return k;
}

std::string ShaderKey::defines() const {
  std::string d;
  d += env == EnvKind::Cube ? "#define ENV_CUBE\n" : env == EnvKind::BuiltIn ? "#define ENV_BUILTIN\n"
                                                                             : "#define ENV_NONE\n";
  if (normal_map) d += tangent_worksheet ? "#define HAS_NORMAL_MAP\n#define TANGENT_WORKSHEET\n"
                                         : "#define HAS_NORMAL_MAP\n#define TANGENT_VERTEX\n";
  if (texcoord) d += "#define HAS_TEXCOORD\n";
  if (tangent_attribute) d += "#define HAS_TANGENT\n";
  if (base_color_map) d += "#define HAS_BASE_COLOR_MAP\n";
  if (texcoord1) d += "#define HAS_TEXCOORD1\n";
  if (base_color_uv1) d += "#define BASE_COLOR_UV1\n";
  if (normal_uv1) d += "#define NORMAL_UV1\n";
  if (base_color_uv_transform) d += "#define BASE_COLOR_UV_TRANSFORM\n";
  if (normal_uv_transform) d += "#define NORMAL_UV_TRANSFORM\n";
  if (double_sided) d += "#define DOUBLE_SIDED\n";
  if (alpha_mode == AlphaMode::Mask) d += "#define ALPHA_MASK\n";
  if (alpha_mode == AlphaMode::Blend) d += "#define ALPHA_BLEND\n";
  if (unlit) d += "#define UNLIT\n";
#ifdef GP_RENDER_HOOKS
  if (bench_per_vertex_normals) d += "#define BENCH_PER_VERTEX_NORMALS\n";
  if (audit == AuditOutput::LinearColor) d += "#define AUDIT_LINEAR\n";
  if (audit == AuditOutput::Reflection) d += "#define AUDIT_REFLECTION\n";
  if (audit_unguarded) d += "#define AUDIT_UNGUARDED\n";
#endif
  if (env_rough) d += "#define ENV_ROUGH\n";
  if (exposure) d += "#define EXPOSURE\n";
  if (tone_map == ToneMap::Clamp) d += "#define TONEMAP_CLAMP\n";
  if (tone_map == ToneMap::Neutral) d += "#define TONEMAP_NEUTRAL\n";
  if (pbr) d += "#define PBR\n";
  if (metallic_roughness_map) d += "#define METALLIC_ROUGHNESS_MAP\n";
  if (metallic_roughness_uv1) d += "#define MR_UV1\n";
  if (metallic_roughness_uv_transform) d += "#define MR_UV_TRANSFORM\n";
  if (occlusion_map) d += "#define OCCLUSION_MAP\n";
  if (occlusion_uv1) d += "#define OCCLUSION_UV1\n";
  if (occlusion_uv_transform) d += "#define OCCLUSION_UV_TRANSFORM\n";
  if (occlusion_from_mr) d += "#define OCCLUSION_FROM_MR\n";
  // The texel variable of preview.frag that holds a host map's read.
  auto texel = [](AlphaHost h) {
    return h == AlphaHost::Normal ? "normal_texel.a" : h == AlphaHost::Emissive ? "emissive_texel.a" : "base_texel.a";
  };
  if (roughness_host != AlphaHost::Own)
    d += std::string("#define MR_IN_ALPHA\n#define ROUGHNESS_TEXEL ") + texel(roughness_host) + "\n#define METAL_TEXEL " +
         texel(metal_host) + "\n";
  if (occlusion_host != AlphaHost::Own)
    d += std::string("#define OCCLUSION_IN_ALPHA\n#define OCCLUSION_TEXEL ") + texel(occlusion_host) + "\n";
  if (emissive) d += "#define EMISSIVE\n";
  if (emissive_map) d += "#define EMISSIVE_MAP\n";
  if (emissive_uv1) d += "#define EMISSIVE_UV1\n";
  if (emissive_uv_transform) d += "#define EMISSIVE_UV_TRANSFORM\n";
  if (vertex_color) d += "#define VERTEX_COLOR\n";
  return d;
}

ShaderKey primitiveShaderKey(const Primitive& prim, const Material* mat, EnvKind env,
                             const RenderSettings& settings, bool rough_environment) {
  ShaderKey k = shaderKeyFor(prim, mat, env, settings.part, settings.tangent_frame, settings.shading);
#ifdef GP_RENDER_HOOKS
  k.audit = settings.audit;
  k.audit_unguarded = settings.audit_unguarded;
  k.bench_per_vertex_normals = settings.bench_per_vertex_normals;
#endif
  k.exposure = settings.exposure != 0.0f;
  k.tone_map = settings.tone_map;
  // Roughness 0 keeps the mirror variant: the worksheet's lookup, unchanged. (pbr reads the
  // prefiltered cube whenever it is lit: pbrLit.)
  k.env_rough = !k.pbr && settings.roughness && rough_environment && settings.part >= 3 && mat && mat->roughness_factor > 0.0f && !k.unlit;
  return k;
}

ShaderKey backgroundShaderKey(EnvKind env, const RenderSettings& settings) {
  ShaderKey k = backgroundKey(env);
#ifdef GP_RENDER_HOOKS
  k.audit = settings.audit;
  k.audit_unguarded = settings.audit_unguarded;
#endif
  k.exposure = settings.exposure != 0.0f;
  k.tone_map = settings.tone_map;
  return k;
}

bool backgroundPass(EnvKind env, const RenderSettings& settings) {
  // Part 1's default background is a colour (options.cpp); an explicit env is drawn in any part.
  return settings.background.mode == BackgroundMode::Env && env != EnvKind::None;
}

bool roughEnvironment(const Scene& scene, const RenderSettings& settings) {
  return settings.roughness && scene.env_kind == EnvKind::Cube && scene.environment.has_value();
}

bool pbrLit(const ShaderKey& k) { return k.pbr && !k.unlit; }

EnvironmentNeeds environmentNeeds(const Scene& scene, const RenderSettings& settings) {
  EnvironmentNeeds n;
  const bool rough = roughEnvironment(scene, settings);
  const bool lit_env = scene.env_kind == EnvKind::BuiltIn || (scene.env_kind == EnvKind::Cube && scene.environment);
  for (const MeshInstance& inst : scene.instances)
    for (const Primitive& prim : scene.meshes[size_t(inst.mesh)].primitives) {
      const Material* mat = prim.material >= 0 ? &scene.materials[size_t(prim.material)] : nullptr;
      const ShaderKey k = primitiveShaderKey(prim, mat, scene.env_kind, settings, rough);
      if (k.env_rough) n.prefiltered = true;
      if (pbrLit(k)) {
        n.brdf_table = true;
        if (lit_env) n.irradiance_sh = n.prefiltered = true;
      }
    }
  n.builtin_cube = scene.env_kind == EnvKind::BuiltIn && n.prefiltered;
  return n;
}

}  // namespace gp
