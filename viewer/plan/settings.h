// What a picture is made with, and the shader variants that follow from it: the render
// settings every front end builds from its options (gp::renderSettings), and per primitive
// the full shader key (every define the renderer compiles), computed here once for the
// renderer and for `info`. GL-free: no GL header, no GL call (CPU-only code includes this,
// never render/renderer.h).
#pragma once

#include <string>

#include "scene.h"

namespace gp {

enum class BackgroundMode { Env,
                            Transparent,
                            Color };

struct Background {
  BackgroundMode mode = BackgroundMode::Env;
  glm::vec3 color{0.0f};  // sRGB-encoded, [0, 1] (for Color)
};

#ifdef GP_RENDER_HOOKS
// The test and benchmark build of the plan and the renderer (gp_plan_hooks, gp_render_hooks:
// viewer/CMakeLists.txt) alone has these switches; the shipped libraries have none.
// A numerics audit output (docs/numerics.md), for tests only. It needs a float target
// (OffscreenTarget::createAudit): the values are not sRGB-encoded.
enum class AuditOutput {
  None,
  LinearColor,  // the linear colour before the clamp and the sRGB encode
  Reflection,  // the world-space environment lookup direction (reflection or background ray)
};
#endif

// --tonemap: None is the plain clamp inside the sRGB encode; Clamp states it explicitly
// (the same pixels); Neutral is the Khronos PBR Neutral curve.
enum class ToneMap { None,
                     Clamp,
                     Neutral };

struct RenderSettings {
  int part = 4;  // worksheet part 1..4
  Background background;
  TangentFrameRequest tangent_frame = TangentFrameRequest::Auto;
#ifdef GP_RENDER_HOOKS
  AuditOutput audit = AuditOutput::None;
  bool audit_unguarded = false;  // audit only: drop the shader's NaN guards (plants NaN)
  bool bench_per_vertex_normals = false;  // benchmark only (bench/sweep_*)
#endif
  // Environments and HDR (docs/environments.md).
  float exposure = 0.0f;  // --exposure EV: the linear colour times 2^EV
  ToneMap tone_map = ToneMap::None;  // --tonemap, just before the one sRGB encode
  double env_rotate_deg = 0.0;  // --env-rotate: about +Y, counter-clockwise from above
  // --roughness: materials with roughness > 0 read Environment::rough_levels (Cube only).
  bool roughness = false;
  Shading shading = Shading::Auto;  // --shading auto|worksheet|pbr
  // --spp N: environment samples per ray of the CPU reference's pbr integrator (the GL path
  // refuses the option); 0 = the reference's default.
  int spp = 0;
};

// Where a scalar map of the pbr model is read (plan/plan.h, planFor): its own texture, or the
// alpha of another map's texture that carries it (an RGB map's free fourth channel; one read
// fewer per fragment).
enum class AlphaHost { Own,
                       Normal,
                       Emissive,
                       BaseColor };

// The shader variant of one draw: derived from the scene and the settings by
// primitiveShaderKey / backgroundShaderKey (pure functions), then planFor's packing.
struct ShaderKey {
  EnvKind env = EnvKind::BuiltIn;
  bool normal_map = false;  // Part 4 with a usable normal map (needs TEXCOORD_0)
  bool tangent_worksheet = false;  // rotate_to_normal, else the per-vertex tangent
  bool texcoord = false;
  bool tangent_attribute = false;
  bool base_color_map = false;
  // Material variants (issue 9): each adds a define only when a primitive needs it.
  bool texcoord1 = false;  // TEXCOORD_1 is read (a map uses set 1)
  bool base_color_uv1 = false;  // the base colour map reads TEXCOORD_1
  bool normal_uv1 = false;  // the normal map reads TEXCOORD_1
  bool base_color_uv_transform = false;  // KHR_texture_transform on the base colour map
  bool normal_uv_transform = false;  // KHR_texture_transform on the normal map
  bool double_sided = false;  // back faces drawn, the normal turned toward the eye
  AlphaMode alpha_mode = AlphaMode::Opaque;  // Parts 3-4: MASK discards, BLEND outputs alpha
  bool unlit = false;  // Parts 3-4: KHR_materials_unlit, the base colour as is
#ifdef GP_RENDER_HOOKS
  AuditOutput audit = AuditOutput::None;
  bool audit_unguarded = false;
  bool bench_per_vertex_normals = false;
#endif
  bool exposure = false;  // EXPOSURE: --exposure is not 0
  ToneMap tone_map = ToneMap::None;  // TONEMAP_CLAMP / TONEMAP_NEUTRAL
  bool env_rough = false;  // ENV_ROUGH: --roughness and a material roughness > 0
  // The pbr model (--shading, docs/pbr.md): PBR, and only what the material uses.
  bool pbr = false;  // PBR: glTF metallic-roughness lit by the environment
  bool metallic_roughness_map = false;  // METALLIC_ROUGHNESS_MAP (unit 4)
  bool metallic_roughness_uv1 = false;  // MR_UV1
  bool metallic_roughness_uv_transform = false;  // MR_UV_TRANSFORM
  bool occlusion_map = false;  // OCCLUSION_MAP (unit 5; strength != 0)
  bool occlusion_uv1 = false;  // OCCLUSION_UV1
  bool occlusion_uv_transform = false;  // OCCLUSION_UV_TRANSFORM
  // OCCLUSION_FROM_MR: the occlusion map is the metallicRoughness map's image read the same
  // way (an ORM texture, glTF's packing): its red comes from that one read, no second one.
  bool occlusion_from_mr = false;
  // planFor's packing: roughness and metal (the two or neither) and the occlusion read from
  // another map's alpha (MR_IN_ALPHA, OCCLUSION_IN_ALPHA); metallic_roughness_map is then
  // false (no read of unit 4), occlusion_map stays true (its strength applies).
  AlphaHost roughness_host = AlphaHost::Own, metal_host = AlphaHost::Own, occlusion_host = AlphaHost::Own;
  bool emissive = false;  // EMISSIVE: factor x strength is not black
  bool emissive_map = false;  // EMISSIVE_MAP (unit 6)
  bool emissive_uv1 = false;  // EMISSIVE_UV1
  bool emissive_uv_transform = false;  // EMISSIVE_UV_TRANSFORM
  bool vertex_color = false;  // VERTEX_COLOR: COLOR_0 multiplies the base colour
  auto operator<=>(const ShaderKey&) const = default;
  std::string defines() const;  // the #define lines of this variant
};

// Which frame a primitive's normal map uses: worksheet (rotate_to_normal), gltf (its
// TANGENT attribute) or uv (tangents generated from TEXCOORD_0).
enum class TangentFrame { None,
                          Worksheet,
                          Gltf,
                          Uv };
TangentFrame tangentFrameFor(const Primitive& prim, const Material* mat, TangentFrameRequest req);

// The material part of a mesh primitive's variant for `part` and the scene's environment
// kind (no settings-wide defines: primitiveShaderKey adds those).
ShaderKey shaderKeyFor(const Primitive& prim, const Material* mat, EnvKind env, int part,
                       TangentFrameRequest req, Shading shading = Shading::Worksheet);

// A pbr variant that reads the light (not KHR_materials_unlit).
bool pbrLit(const ShaderKey& key);

// The full variant of a mesh primitive: shaderKeyFor plus the audit output, EXPOSURE, the
// tone curve and ENV_ROUGH. `rough_environment`: the prefiltered cube is there to read
// (roughEnvironment, or what the renderer uploaded).
ShaderKey primitiveShaderKey(const Primitive& prim, const Material* mat, EnvKind env,
                             const RenderSettings& settings, bool rough_environment);

// The environment part of the background quad's variant.
ShaderKey backgroundKey(EnvKind env);

// The full variant of the background quad.
ShaderKey backgroundShaderKey(EnvKind env, const RenderSettings& settings);

// Whether the background quad is drawn: an environment behind the scene (--background env,
// Part 1's default being a colour) and one to draw (not EnvKind::None).
bool backgroundPass(EnvKind env, const RenderSettings& settings);

// Whether `render` reads a prefiltered cube for `scene`: --roughness and a cube environment
// (the front ends prefilter it before the upload: the light's mips, the cache or computed).
bool roughEnvironment(const Scene& scene, const RenderSettings& settings);

// The environment data a scene's variants read (decided here once, for the renderer, the
// front ends' preparation and `info`): the 9 SH irradiance coefficients (uniforms), the
// split-sum BRDF table (a 2D texture) and the prefiltered cube (the --roughness levels),
// each only where some drawn primitive's variant reads it.
struct EnvironmentNeeds {
  bool irradiance_sh = false;  // a lit pbr primitive under a cube or the built-in sky
  bool brdf_table = false;  // a lit pbr primitive
  bool prefiltered = false;  // --roughness on a rough worksheet metal, or a lit pbr primitive (cube or built-in)
  bool builtin_cube = false;  // the built-in sky baked into a cube for the above (EnvKind::BuiltIn)
};
EnvironmentNeeds environmentNeeds(const Scene& scene, const RenderSettings& settings);

}  // namespace gp
