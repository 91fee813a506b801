// preview.frag: the worksheet's four parts.
// Defines honoured:
//   ENV_CUBE | ENV_BUILTIN | ENV_NONE  where the environment comes from (cube texture on
//                                      unit 0, the analytic default, or the background colour)
//   HAS_NORMAL_MAP                     bump mapping (Part 4): normal map on unit 1
//   TANGENT_WORKSHEET | TANGENT_VERTEX the tangent frame of the normal map: rotate_to_normal,
//                                      or the per-vertex TANGENT (glTF or UV-generated)
//   HAS_BASE_COLOR_MAP                 base colour texture on unit 2 (needs HAS_TEXCOORD)
//   HAS_TEXCOORD, HAS_TANGENT          the varyings of preview.vert
//   HAS_TEXCOORD1                      v_texcoord1 (TEXCOORD_1) is read
//   BASE_COLOR_UV1 | NORMAL_UV1        that map reads TEXCOORD_1, else TEXCOORD_0
//   BASE_COLOR_UV_TRANSFORM, NORMAL_UV_TRANSFORM
//                                      KHR_texture_transform: uv' = (M * vec3(uv, 1)).xy
//   DOUBLE_SIDED                       back faces shade with the normal turned toward the eye
//   ALPHA_MASK | ALPHA_BLEND           base alpha below u_alpha_cutoff is discarded, or is the
//                                      output alpha (straight; the renderer blends)
//   UNLIT                              KHR_materials_unlit: the colour is the base colour
//   ENV_ROUGH                          rough metal (--roughness, needs ENV_CUBE): reflections
//                                      read the prefiltered levels on unit 3 at u_roughness
//   EXPOSURE                           --exposure: the linear colour times u_exposure_scale
//   TONEMAP_CLAMP | TONEMAP_NEUTRAL    --tonemap: clamp, or Khronos PBR Neutral, just before the
//                                      one sRGB encode (neither: srgbEncode's clamp alone)
//   AUDIT_LINEAR | AUDIT_REFLECTION    numerics audit (tests only, RGBA32F target): write the
//                                      linear colour before the encode, or the lookup direction
//   AUDIT_UNGUARDED                    audit only: drop the NaN guards (safeNormalize), so that
//                                      a test can plant a NaN and see the audit catch it
//   BENCH_PER_VERTEX_NORMALS           benchmark only (bench/sweep_*): the normal is normalised
//                                      in the vertex shader and not again here
//   PBR                                glTF metallic-roughness lit by the environment (docs/pbr.md):
//                                      diffuse from the 9 SH coefficients u_sh (cube or built-in),
//                                      specular from the prefiltered levels (unit 3) and the
//                                      split-sum table (unit 7); ENV_NONE: a uniform light of the
//                                      background colour
//   METALLIC_ROUGHNESS_MAP, MR_UV1, MR_UV_TRANSFORM      unit 4: blue = metal, green = roughness
//   OCCLUSION_MAP, OCCLUSION_UV1, OCCLUSION_UV_TRANSFORM unit 5: red, on the indirect light
//   OCCLUSION_FROM_MR                  (with OCCLUSION_MAP) an ORM texture: the occlusion is the
//                                      red of the metallicRoughness read, unit 5 unused
//   EMISSIVE, EMISSIVE_MAP, EMISSIVE_UV1, EMISSIVE_UV_TRANSFORM
//                                      u_emissive (factor x strength), times unit 6 (sRGB)
//   MR_IN_ALPHA, ROUGHNESS_TEXEL, METAL_TEXEL
//                                      (no METALLIC_ROUGHNESS_MAP) roughness and metal are the
//                                      alpha of other maps' reads: ROUGHNESS_TEXEL and
//                                      METAL_TEXEL name them (normal_texel.a, emissive_texel.a,
//                                      base_texel.a), the plan's packing (docs/pbr.md)
//   OCCLUSION_IN_ALPHA, OCCLUSION_TEXEL
//                                      (with OCCLUSION_MAP) the occlusion is such an alpha, unit 5
//                                      unused
//   VERTEX_COLOR                       COLOR_0 (v_color) multiplies the base colour (pbr only)
in vec3 v_texdir;
in vec3 v_position;
#ifdef HAS_TEXCOORD
in vec2 v_texcoord0;
#endif
#ifdef HAS_TANGENT
in vec4 v_tangent;
#endif
#ifdef HAS_TEXCOORD1
in vec2 v_texcoord1;
#endif
#ifdef BASE_COLOR_UV_TRANSFORM
uniform mat3 u_base_color_uv_transform;
#endif
#ifdef NORMAL_UV_TRANSFORM
uniform mat3 u_normal_uv_transform;
#endif
#ifdef ALPHA_MASK
uniform float u_alpha_cutoff;
#endif
#ifdef VERTEX_COLOR
in vec4 v_color;
#endif
#ifdef PBR
uniform float u_metallic;
uniform sampler2D u_brdf_lut;  // unit 7: (A, B) by (n.v, roughness)
#if !defined(ENV_NONE)
#define PBR_IBL
uniform vec3 u_sh[9];            // irradiance E(n), the cube's frame, before intensity
uniform mat3 u_ibl_rotation_t;   // the lookup rule's matrix of the prefiltered cube
uniform float u_ibl_intensity;
#endif
#endif
#ifdef METALLIC_ROUGHNESS_MAP
uniform sampler2D u_metallic_roughness_map;  // unit 4
#endif
#ifdef MR_UV_TRANSFORM
uniform mat3 u_metallic_roughness_uv_transform;
#endif
#ifdef OCCLUSION_MAP
#if !defined(OCCLUSION_FROM_MR) && !defined(OCCLUSION_IN_ALPHA)
uniform sampler2D u_occlusion_map;  // unit 5
#endif
uniform float u_occlusion_strength;
#endif
#ifdef OCCLUSION_UV_TRANSFORM
uniform mat3 u_occlusion_uv_transform;
#endif
#ifdef EMISSIVE
uniform vec3 u_emissive;  // emissiveFactor x emissiveStrength, linear
#endif
#ifdef EMISSIVE_MAP
uniform sampler2D u_emissive_map;  // unit 6
#endif
#ifdef EMISSIVE_UV_TRANSFORM
uniform mat3 u_emissive_uv_transform;
#endif

uniform bool u_reflective;      // mirror (Parts 3, 4) or texture coordinate as is
uniform vec3 u_eye;             // eye position in the camera-relative world (the origin)
uniform vec4 u_base_color_factor;
uniform float u_alpha;          // output alpha
#ifdef ENV_CUBE
uniform samplerCube u_env;      // unit 0
uniform mat3 u_env_rotation_t;  // transpose(R(q)) of the light's rotation
uniform float u_env_intensity;
#endif
#if defined(ENV_ROUGH) || defined(PBR_IBL)
uniform samplerCube u_env_rough;  // unit 3: level i serves roughness i / u_env_rough_max_lod
uniform float u_env_rough_max_lod;
#endif
#if defined(ENV_ROUGH) || defined(PBR)
uniform float u_roughness;
#endif
#ifdef EXPOSURE
uniform float u_exposure_scale;  // 2^EV
#endif
#ifdef ENV_BUILTIN
uniform mat3 u_env_rotation_t;
#endif
#ifdef ENV_NONE
uniform vec3 u_background_linear;
#endif
#ifdef HAS_NORMAL_MAP
uniform sampler2D u_normal_map;  // unit 1
uniform float u_normal_scale;
#endif
#ifdef HAS_BASE_COLOR_MAP
uniform sampler2D u_base_color_map;  // unit 2
#endif

out vec4 o_color;

#ifdef HAS_BASE_COLOR_MAP
vec2 baseColorUv() {
#ifdef BASE_COLOR_UV1
  vec2 uv = v_texcoord1;
#else
  vec2 uv = v_texcoord0;
#endif
#ifdef BASE_COLOR_UV_TRANSFORM
  uv = (u_base_color_uv_transform * vec3(uv, 1.0)).xy;
#endif
  return uv;
}
#endif

#ifdef HAS_NORMAL_MAP
vec2 normalUv() {
#ifdef NORMAL_UV1
  vec2 uv = v_texcoord1;
#else
  vec2 uv = v_texcoord0;
#endif
#ifdef NORMAL_UV_TRANSFORM
  uv = (u_normal_uv_transform * vec3(uv, 1.0)).xy;
#endif
  return uv;
}
#endif

#ifdef METALLIC_ROUGHNESS_MAP
vec2 metallicRoughnessUv() {
#ifdef MR_UV1
  vec2 uv = v_texcoord1;
#else
  vec2 uv = v_texcoord0;
#endif
#ifdef MR_UV_TRANSFORM
  uv = (u_metallic_roughness_uv_transform * vec3(uv, 1.0)).xy;
#endif
  return uv;
}
#endif

#if defined(OCCLUSION_MAP) && !defined(OCCLUSION_FROM_MR) && !defined(OCCLUSION_IN_ALPHA)
#define OCCLUSION_OWN_READ
#endif
#ifdef OCCLUSION_OWN_READ
vec2 occlusionUv() {
#ifdef OCCLUSION_UV1
  vec2 uv = v_texcoord1;
#else
  vec2 uv = v_texcoord0;
#endif
#ifdef OCCLUSION_UV_TRANSFORM
  uv = (u_occlusion_uv_transform * vec3(uv, 1.0)).xy;
#endif
  return uv;
}
#endif

#ifdef EMISSIVE_MAP
vec2 emissiveUv() {
#ifdef EMISSIVE_UV1
  vec2 uv = v_texcoord1;
#else
  vec2 uv = v_texcoord0;
#endif
#ifdef EMISSIVE_UV_TRANSFORM
  uv = (u_emissive_uv_transform * vec3(uv, 1.0)).xy;
#endif
  return uv;
}
#endif

#ifdef ENV_BUILTIN
// The built-in default environment, computed here with no texture: a blue sky fading to a
// pale horizon, a brown ground with a checker of 22.5-degree cells, and a small sun toward
// (+X, +Y, +Z) so that orientation and reflections read clearly.
vec3 builtinEnvironment(vec3 d) {
  const float kPi = 3.14159265358979;
  const vec3 zenith = vec3(0.10, 0.25, 0.65);
  const vec3 horizon = vec3(0.80, 0.82, 0.85);
  const vec3 ground = vec3(0.22, 0.16, 0.10);
  float y = clamp(d.y, -1.0, 1.0);
  vec3 c;
  if (y >= 0.0) {
    c = mix(horizon, zenith, pow(y, 0.5));
  } else {
    float cells = floor(atan(d.z, d.x) * 8.0 / kPi) + floor(asin(y) * 8.0 / kPi);
    c = mix(horizon * 0.5, ground, pow(-y, 0.35)) * (mod(cells, 2.0) < 0.5 ? 1.0 : 0.6);
  }
  float sun = dot(d, normalize(vec3(0.5, 0.6, 0.62)));
  return sun > 0.9990 ? vec3(4.0) : c;
}
#endif

// The one environment lookup of conventions.md: every direction (normal, reflection,
// background ray) goes through here. OpenGL's cube lookup is left-handed: negate x.
vec3 environment(vec3 d) {
#if defined(ENV_CUBE)
  return u_env_intensity * texture(u_env, u_env_rotation_t * vec3(-d.x, d.y, d.z)).rgb;
#elif defined(ENV_BUILTIN)
  return builtinEnvironment(normalize(u_env_rotation_t * d));
#else
  return u_background_linear;
#endif
}

#ifdef ENV_ROUGH
// The rough-metal lookup: the same rule as environment(), in the prefiltered levels.
vec3 environmentRough(vec3 d) {
  vec3 c = u_env_rotation_t * vec3(-d.x, d.y, d.z);
  return u_env_intensity * textureLod(u_env_rough, c, u_roughness * u_env_rough_max_lod).rgb;
}
#endif

#ifdef PBR
// Irradiance E(n) of the environment (before its intensity): the nine coefficients of
// conventions.md (Ramamoorthi and Hanrahan's real basis, no Condon-Shortley phase) at the
// direction the lookup rule gives n in the cube's frame. ENV_NONE: a uniform light of the
// background colour, E = pi * colour.
vec3 irradiance(vec3 n) {
#ifdef PBR_IBL
  vec3 c = u_ibl_rotation_t * vec3(-n.x, n.y, n.z);
  vec3 e = u_sh[0] * 0.282094792
         + u_sh[1] * (0.488602512 * c.y) + u_sh[2] * (0.488602512 * c.z) + u_sh[3] * (0.488602512 * c.x)
         + u_sh[4] * (1.092548431 * c.x * c.y) + u_sh[5] * (1.092548431 * c.y * c.z)
         + u_sh[6] * (0.315391565 * (3.0 * c.z * c.z - 1.0)) + u_sh[7] * (1.092548431 * c.x * c.z)
         + u_sh[8] * (0.546274215 * (c.x * c.x - c.y * c.y));
  return u_ibl_intensity * max(e, vec3(0.0));  // nine terms ring below 0 behind a bright light
#else
  return 3.14159265358979 * u_background_linear;
#endif
}

// The specular light arriving along `dir` for roughness r: the environment itself at r = 0
// (the worksheet's mirror lookup, so that a white metal mirror is Part 3), else the prefiltered
// levels, read with the same lookup rule.
vec3 specularLight(vec3 dir, float r) {
#ifdef PBR_IBL
  vec3 rough = u_ibl_intensity *
      textureLod(u_env_rough, u_ibl_rotation_t * vec3(-dir.x, dir.y, dir.z), r * u_env_rough_max_lod).rgb;
#if defined(METALLIC_ROUGHNESS_MAP) || defined(MR_IN_ALPHA)
  // r varies per texel: both read outside any branch (implicit derivatives need uniform flow).
  vec3 mirror = environment(dir);
  return r > 0.0 ? rough : mirror;
#else
  if (u_roughness > 0.0) return rough;  // a uniform: one lookup
  return environment(dir);
#endif
#else
  return environment(dir);
#endif
}
#endif

#ifdef TONEMAP_NEUTRAL
// Khronos PBR Neutral (github.com/KhronosGroup/ToneMapping): linear in, [0, 1] out; colours
// below 0.76 pass unchanged but for a small black offset.
vec3 pbrNeutral(vec3 color) {
  const float start_compression = 0.8 - 0.04;
  const float desaturation = 0.15;
  float x = min(color.r, min(color.g, color.b));
  float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
  color -= offset;
  float peak = max(color.r, max(color.g, color.b));
  if (peak < start_compression) return color;
  const float d = 1.0 - start_compression;
  float new_peak = 1.0 - d * d / (peak + d - start_compression);
  color *= new_peak / peak;
  float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
  return mix(color, vec3(new_peak), g);
}
#endif

#if defined(HAS_NORMAL_MAP) && defined(TANGENT_WORKSHEET)
// The worksheet's change of basis (Frisvad 2012, revisited by Duff et al. 2017).
vec3 rotate_to_normal(vec3 n, vec3 v) {
  // Not sign(n.z + 1.0e-12): in float that sum is exactly 0 for n.z = -1e-12, sign() gives 0
  // and the frame collapses (docs/numerics.md). A two-valued sign keeps it orthonormal.
  float sgn_nz = n.z >= 0.0 ? 1.0 : -1.0;
  float a = -1.0/(1.0 + abs(n.z));
  float b = n.x*n.y*a;
  return vec3(1.0 + n.x*n.x*a, b, -sgn_nz*n.x)*v.x
       + vec3(sgn_nz*b, sgn_nz*(1.0 + n.y*n.y*a), -n.y)*v.y
       + n*v.z;
}
#endif

// A zero, tiny, huge or NaN vector would turn every later step into NaN (normalize(0) is
// 0 * inf); such inputs take `fallback` instead. NaN fails both comparisons.
vec3 safeNormalize(vec3 d, vec3 fallback) {
#ifdef AUDIT_UNGUARDED
  return normalize(d);
#else
  float len2 = dot(d, d);
  return (len2 > 1.0e-30 && len2 < 1.0e30) ? d * inversesqrt(len2) : fallback;
#endif
}

vec3 srgbEncode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  vec3 texdir = v_texdir;
#ifdef DOUBLE_SIDED
  // A back face of a double-sided material: its normal turned toward the eye (glTF).
  if (!gl_FrontFacing) texdir = -texdir;
#endif
  float alpha = u_alpha;
  vec3 color;
  vec3 dir;  // the environment lookup direction (what AUDIT_REFLECTION writes)
  if (u_reflective) {
    // The view vector first: it is the fallback of a degenerate normal (a zero or NaN
    // normal faces the eye). The eye is the origin of the camera-relative world.
    vec3 v = safeNormalize(v_position - u_eye, vec3(0.0, 0.0, -1.0));
    // Normalised before any use: interpolation shortens the normal, and rotate_to_normal
    // needs a unit vector.
#ifdef BENCH_PER_VERTEX_NORMALS
    vec3 n = texdir;  // benchmark only: normalised per vertex, used as interpolated
#else
    vec3 n = safeNormalize(texdir, -v);
#endif
#ifdef HAS_NORMAL_MAP
    // Linear data: [0,1] -> [-1,1], xy scaled by normalTexture.scale, normalised.
    vec4 normal_texel = texture(u_normal_map, normalUv());
    vec3 t = normal_texel.rgb * 2.0 - 1.0;
    // An exact 0.5 texel (or scale 0 on a flat texel) is a zero vector: take the unbumped normal.
    t = safeNormalize(vec3(t.xy * u_normal_scale, t.z), vec3(0.0, 0.0, 1.0));
#if defined(TANGENT_WORKSHEET)
    n = safeNormalize(rotate_to_normal(n, t), n);
#else
    // A tangent parallel to n (or zero) has no direction left after Gram-Schmidt: any
    // perpendicular will do.
    vec3 any_tg = cross(abs(n.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0), n);
    vec3 tg = safeNormalize(v_tangent.xyz - n * dot(n, v_tangent.xyz), normalize(any_tg));
    vec3 bt = cross(n, tg) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
    n = safeNormalize(tg * t.x + bt * t.y + n * t.z, n);
#endif
#endif
    vec4 base = u_base_color_factor;
#ifdef HAS_BASE_COLOR_MAP
    vec4 base_texel = texture(u_base_color_map, baseColorUv());
    base *= base_texel;
#endif
#ifdef VERTEX_COLOR
    base *= v_color;
#endif
#if defined(ALPHA_MASK)
    if (base.a < u_alpha_cutoff) discard;
#elif defined(ALPHA_BLEND)
    alpha = base.a;
#endif
    dir = reflect(v, n);
#ifdef UNLIT
    color = base.rgb;  // linear; the one encode below
#elif defined(PBR)
    // glTF 2.0 Appendix B under image-based light, split sum (docs/pbr.md).
#ifdef EMISSIVE_MAP
    vec4 emissive_texel = texture(u_emissive_map, emissiveUv());
#endif
    float metallic = u_metallic, roughness = u_roughness;
#ifdef METALLIC_ROUGHNESS_MAP
    vec4 mr = texture(u_metallic_roughness_map, metallicRoughnessUv());
    metallic *= mr.b;
    roughness *= mr.g;
#elif defined(MR_IN_ALPHA)
    metallic *= METAL_TEXEL;
    roughness *= ROUGHNESS_TEXEL;
#endif
    metallic = clamp(metallic, 0.0, 1.0);
    roughness = clamp(roughness, 0.0, 1.0);
    float n_v = clamp(dot(n, -v), 0.0, 1.0);
    vec2 ab = texture(u_brdf_lut, vec2(n_v, roughness)).rg;
    vec3 f0 = mix(vec3(0.04), base.rgb, metallic);
    vec3 specular = specularLight(dir, roughness) * (f0 * ab.x + ab.y);
    // The dielectric's diffuse takes what its Fresnel term leaves (1 - F); the metal has none.
    vec3 diffuse = base.rgb * (1.0 - metallic) * (1.0 - (0.04 * ab.x + ab.y)) * irradiance(n) / 3.14159265358979;
    color = diffuse + specular;
#ifdef OCCLUSION_MAP
#if defined(OCCLUSION_FROM_MR)
    float occlusion = mr.r;  // the same texel the metallicRoughness read gave
#elif defined(OCCLUSION_IN_ALPHA)
    float occlusion = OCCLUSION_TEXEL;
#else
    float occlusion = texture(u_occlusion_map, occlusionUv()).r;
#endif
    color *= 1.0 + u_occlusion_strength * (occlusion - 1.0);
#endif
#ifdef EMISSIVE
    vec3 emissive = u_emissive;
#ifdef EMISSIVE_MAP
    emissive *= emissive_texel.rgb;
#endif
    color += emissive;
#endif
#elif defined(ENV_ROUGH)
    color = environmentRough(dir) * base.rgb;
#else
    color = environment(dir) * base.rgb;
#endif
  } else {
    dir = safeNormalize(texdir, vec3(0.0, 0.0, -1.0));
    color = environment(dir);
  }
#if defined(AUDIT_LINEAR)
  o_color = vec4(color, alpha);
#elif defined(AUDIT_REFLECTION)
  o_color = vec4(dir, alpha);
#else
#ifdef EXPOSURE
  color *= u_exposure_scale;
#endif
#if defined(TONEMAP_NEUTRAL)
  color = pbrNeutral(color);
#elif defined(TONEMAP_CLAMP)
  color = clamp(color, 0.0, 1.0);
#endif
  // The output's one sRGB encode.
  o_color = vec4(srgbEncode(color), alpha);
#endif
}
