// The reference renderer: an independent CPU ground truth for the worksheet's four parts on
// a sphere. Per pixel an analytic ray-sphere intersection (exact normal, exact spherical
// texture coordinate, exact reflection), K x K sub-pixel rays averaged in linear light,
// bilinear mip-0 texture sampling, all in double precision. It shares no shading code with
// the GLSL path and needs no GL context.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "plan/camera.h"
#include "plan/settings.h"
#include "scene.h"

namespace gp {

// The sphere a scene's geometry describes, in world space.
struct SphereFit {
  glm::dvec3 center{0.0};
  double radius = 0.0;
  double max_deviation = 0.0;  // largest |distance - radius| over the vertices, world units
  int mesh_instance = -1;  // the instance that carries it
  int primitive = -1;  // its primitive (the material comes from it)
};

// Fits a sphere to the world-space vertices of every drawn primitive: centre = the
// least-squares sphere through the distinct positions (repeated or crowded vertices do not
// move it), radius = their mean distance from it. False + `err` (a sentence naming the file)
// when a vertex is off by more than `tolerance` * radius, when the triangles do not close the
// sphere around that centre (a hemisphere, a cap, a hole), when a vertex normal is more than
// 8 degrees off the radial direction, when there is no geometry, or when primitives use
// different materials or transforms.
bool fitSphere(const Scene& scene, double tolerance, SphereFit* out, std::string* err);

struct ReferenceImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // sRGB-encoded RGBA8, top row first, alpha as the GL path
  std::vector<uint8_t> coverage;  // share of sub-pixel rays that hit the sphere, 0..255
};

// Renders `scene` (its sphere from fitSphere) through `pose` at width x height with ssaa x
// ssaa rays per pixel (1 = through the pixel centre), for settings.part and .background as
// the GL path does. A material that pbrShaded(material, settings.shading, settings.part)
// chooses is shaded by integratePbr with settings.spp samples per ray (0: kDefaultPbrSpp),
// rows in parallel. False + `err` (exit 5) for a tangent frame the reference cannot compute
// (a glTF TANGENT attribute), for --spp where the material takes the worksheet path, and, in
// pbr, for a metallicRoughness, occlusion or emissive texture or COLOR_0, each by its glTF path.
bool renderReference(const Scene& scene, const SphereFit& sphere, const RenderSettings& settings,
                     const CameraPose& pose, int width, int height, int ssaa, ReferenceImage* out,
                     std::string* err);

// The built-in default environment of shaders/preview.frag (builtinEnvironment), ported to
// double: linear radiance for a unit world direction. Kept in sync with the shader by test.
glm::dvec3 builtinEnvironmentReference(const glm::dvec3& d);

// Bilinear mip-0 lookup of a cube map in the lookup frame c (OpenGL face selection and
// (s, t) mapping, faces top row first, clamped at face edges), in linear light.
glm::dvec3 sampleCubeReference(const Environment& env, const glm::dvec3& c);

// The environment radiance for a world direction: the cube map through
// transpose(R(q)) * (-d.x, d.y, d.z) times intensity, the built-in sky, or `background_linear`.
glm::dvec3 environmentReference(const Scene& scene, const glm::dvec3& d,
                                const glm::dvec3& background_linear);

// The glTF metallic-roughness material at one surface point, as the reference integrates it.
struct PbrPoint {
  glm::dvec3 base_color{1.0};  // linear
  double metallic = 1.0;
  double roughness = 1.0;  // perceptual; alpha = roughness^2
};

// The default of --spp: environment samples per ray for --shading pbr.
constexpr int kDefaultPbrSpp = 256;

// f(v, l) of glTF 2.0 Appendix B with its exact mixing: mix(fresnel_mix(0.04, diffuse,
// specular), conductor_fresnel(baseColor, specular), metallic), specular = D V with GGX D and
// the height-correlated Smith V, diffuse = baseColor / pi, Schlick's Fresnel at v.h. Unit
// vectors; 0 below either horizon. roughness 0 has no specular density (a delta): this is
// then the diffuse part alone (integratePbr adds the mirror term).
glm::dvec3 pbrBrdf(const glm::dvec3& n, const glm::dvec3& v, const glm::dvec3& l, const PbrPoint& m);

// The radiance reflected toward v (unit, surface to eye) at the unit normal n: the integral
// of f(v, l) (n.l) radiance(l) over the hemisphere of n, estimated with `spp` directions:
// round(spp (1 + metallic) / 2) GGX half-vector samples (at least 1, none for roughness 0)
// and the rest cosine-weighted (none for metallic 1), each set a Hammersley set shifted by
// a per-ray offset from `seed` (Cranley-Patterson: stratified and decorrelated between rays),
// combined by multiple importance sampling with the balance heuristic (Veach 1997's
// multi-sample form: each sample weighted by 1 / (N_ggx p_ggx(l) + N_cos p_cos(l))).
// Roughness 0 adds the mirror term F(n.v) radiance(reflect(-v, n)) exactly. n.v is taken at
// least 1e-6 (a normal-mapped normal may face away). Deterministic for a given seed.
glm::dvec3 integratePbr(const std::function<glm::dvec3(const glm::dvec3&)>& radiance, const glm::dvec3& n,
                        const glm::dvec3& v, const PbrPoint& m, int spp, uint64_t seed);

}  // namespace gp
