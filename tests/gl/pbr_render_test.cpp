// The pbr shading (docs/pbr.md) through the production renderer: the bridge to the worksheet's
// Parts 3 and 4, the white furnace, the metallicRoughness channels, occlusion, emission, the
// orientation of the irradiance, the NaN audit over every pbr variant, and what a scene
// leaves out. Values are read from the numerics audit output (RenderSettings::audit =
// LinearColor: the linear colour before exposure, tone mapping, the clamp and the encode)
// where a test needs them unclamped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "environment/brdf.h"
#include "gl_support.h"
#include "loader.h"
#include "plan/environment_prep.h"
#include "render/offscreen.h"
#include "test_scenes.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;
using test::Audit;
using test::functionEnvironment;
using test::uvSphere;

// Prepares `scene` as every front end does (prepareEnvironment, no disk cache) and renders it
// into the audit target with `settings` (the background left out: alpha 0 off the geometry).
Audit renderAudit(Scene scene, RenderSettings settings, const CameraPose& pose, int w, int h,
                  AuditOutput out = AuditOutput::LinearColor, Renderer* keep = nullptr) {
  if (!test::ensureContext()) return Audit();
  settings.background.mode = BackgroundMode::Transparent;
  PrepareInfo info;
  prepareEnvironment(&scene, settings, PrepareOptions{}, &info);
  return test::renderAudit(scene, settings, pose, w, h, out, keep);
}

// The unit sphere with a margin.
CameraPose orthoFront() { return test::orthoFront(1.05); }

// One sphere with material `m` (and its images) under `env`.
Scene sphereScene(const Material& m, std::optional<Environment> env, std::vector<Image> images = {},
                  Primitive prim = uvSphere()) {
  Scene s;
  s.file = "pbr test scene";
  s.images = std::move(images);
  s.materials.push_back(m);
  Mesh mesh;
  mesh.primitives.push_back(std::move(prim));
  s.meshes.push_back(std::move(mesh));
  s.instances.push_back({0, 0, glm::dmat4(1.0)});
  if (env) {
    s.env_kind = EnvKind::Cube;
    s.environment = std::move(env);
  } else {
    s.env_kind = EnvKind::None;
  }
  return s;
}

Material material(float metallic, float roughness, glm::vec4 base = glm::vec4(1.0f)) {
  Material m;
  m.base_color_factor = base;
  m.metallic_factor = metallic;
  m.roughness_factor = roughness;
  return m;
}

RenderSettings pbrSettings(int part = 4) {
  RenderSettings s;
  s.part = part;
  s.shading = Shading::Pbr;
  return s;
}

// A 4 x 4 RGB image of one texel value.
Image constantImage(glm::ivec3 texel) { return test::constantImage(texel, 4); }

// The pixel of the orthographic front view where the unit sphere's normal is `n` (n.z > 0).
glm::ivec2 pixelOf(glm::dvec3 n, int size, double half = 1.05) {
  return glm::ivec2(int((n.x / half * 0.5 + 0.5) * size), int((0.5 - n.y / half * 0.5) * size));
}

// ---- The bridge: pbr at metallic 1, roughness 0, white = the worksheet's Parts 3 and 4 ----------

// Max |a - b| over all RGB channels of two RGBA8 pictures, and the alpha must agree.
int maxDifference(const test::Pixels& a, const test::Pixels& b) {
  int worst = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
  return worst;
}

TEST(PbrBridge, WhiteMirrorMetalIsPart3AndPart4) {
  ASSERT_TRUE(test::ensureContext());
  // The worksheet sample (its normal map in Part 4) and the nissibeach sample: white, metallic
  // 1, roughness 0, cube environments with their background.
  for (const char* file : {"samples/worksheet/worksheet.gltf", "samples/nissibeach/nissibeach.gltf"})
    for (int part : {3, 4}) {
      Scene scene = test::loadSource(file);
      std::vector<NamedPose> poses;
      std::string err;
      ASSERT_TRUE(selectCameras(scene, "", 1.0, &poses, &err)) << err;
      RenderSettings ws;
      ws.part = part;
      ws.shading = Shading::Worksheet;
      RenderSettings pbr = ws;
      pbr.shading = Shading::Pbr;
      PrepareInfo info;
      prepareEnvironment(&scene, pbr, PrepareOptions{}, &info);
      ASSERT_TRUE(info.needs.brdf_table && info.needs.irradiance_sh);
      const test::Pixels a = test::render(scene, ws, poses[0].pose, 256, 256, &err);
      ASSERT_TRUE(err.empty()) << err;
      const test::Pixels b = test::render(scene, pbr, poses[0].pose, 256, 256, &err);
      ASSERT_TRUE(err.empty()) << err;
      const int d = maxDifference(a, b);
      std::printf("[pbr] bridge %s part %d: max difference %d levels\n", file, part, d);
      EXPECT_LE(d, 1) << file << " part " << part;
    }
}

// ---- The white furnace ----------------------------------------------------------------------------

// The truth of a white material in a uniform white environment (radiance 1): the integral of
// Appendix B's f(v, l) n.l over the hemisphere, written out here apart from the shader. The
// specular part (F0 A + B with F = F0 + (1 - F0) Fc) integrates D V n.l exactly as the split
// sum's table does, taken with 4096 samples; the dielectric's diffuse part (1 - 0.04 - 0.96
// Fc(v.h)) / pi by stratified cosine quadrature.
double furnaceTruth(double n_v, double roughness, double metallic) {
  const glm::dvec2 ab = roughness > 0.0 ? brdf::splitSumBRDF(n_v, roughness, 4096) : glm::dvec2(1.0 - std::pow(1.0 - n_v, 5.0), std::pow(1.0 - n_v, 5.0));
  const double metal = ab.x + ab.y;
  const glm::dvec3 v(std::sqrt(std::max(0.0, 1.0 - n_v * n_v)), 0.0, n_v);
  double diffuse = 0.0;
  const int k = 128;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double u1 = (i + 0.5) / k, u2 = (j + 0.5) / k;
      const double r = std::sqrt(u1), phi = 2.0 * kPi * u2;
      const glm::dvec3 l(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - u1)));
      const glm::dvec3 h = glm::normalize(v + l);
      const double s = std::pow(1.0 - std::clamp(glm::dot(v, h), 0.0, 1.0), 5.0);
      diffuse += 1.0 - (0.04 + 0.96 * s);  // times 1/pi, times pi for the cosine pdf
    }
  diffuse /= double(k * k);
  const double dielectric = diffuse + 0.04 * ab.x + ab.y;
  return (1.0 - metallic) * dielectric + metallic * metal;
}

TEST(PbrFurnace, WhiteSpheresInAWhiteEnvironment) {
  const int size = 96;
  const Environment white = functionEnvironment([](glm::dvec3) { return glm::vec3(1.0f); });
  for (float metallic : {0.0f, 1.0f})
    for (float roughness : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
      const Audit a = renderAudit(sphereScene(material(metallic, roughness), white), pbrSettings(), orthoFront(), size, size);
      ASSERT_EQ(a.nonFinite(), 0);
      double worst = 0.0, brightest = 0.0;
      int counted = 0;
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          if (!a.covered(x, y)) continue;
          const glm::vec4 c = a.at(x, y);
          brightest = std::max({brightest, double(c.x), double(c.y), double(c.z)});
          // n.v from the pixel centre on the unit sphere. The value check leaves out the rim:
          // for the metal n.v < 0.3 (where the mesh's facets bend the normals), for the
          // dielectric n.v < 0.5, where Appendix B's exact mix is brighter than the light
          // (1.15 at n.v 0.3, roughness 0: it is not energy-conserving there) and the split
          // sum's (1 - (0.04 A + B)) diffuse weight keeps the sphere at 1.
          const double px = ((x + 0.5) / size * 2.0 - 1.0) * 1.05, py = (1.0 - (y + 0.5) / size * 2.0) * 1.05;
          const double n_v = std::sqrt(std::max(0.0, 1.0 - px * px - py * py));
          if (n_v < (metallic > 0.0f ? 0.3 : 0.5)) continue;
          worst = std::max(worst, std::abs(double(c.y) - furnaceTruth(n_v, roughness, metallic)));
          ++counted;
        }
      std::printf("[pbr] furnace metallic %.0f roughness %.2f: max |pbr - truth| %.4f over %d pixels, brightest %.5f\n",
                  metallic, roughness, worst, counted, brightest);
      EXPECT_GT(counted, 2000);
      // Stated in docs/pbr.md: the metal within 0.01 of the truth (n.v >= 0.3), the dielectric
      // within 0.03 (n.v >= 0.5), and never above 1.
      EXPECT_LE(worst, metallic > 0.0f ? 0.01 : 0.03) << "metallic " << metallic << " roughness " << roughness;
      EXPECT_LE(brightest, 1.0 + 2e-3) << "metallic " << metallic << " roughness " << roughness;
    }
}

// ---- Each channel from its component --------------------------------------------------------------

// A metallicRoughness texture of red 1, green 0.5 and blue 0 under factors 1: a dielectric of
// roughness 0.5; red = 1 must not make it metal, and blue (0) decides. Compared with the same
// material given by factors alone (metallic 0, roughness 0.5), and against the swapped texture
// (blue 1, green 0: a mirror metal), which must look different.
TEST(PbrChannels, MetalFromBlueRoughnessFromGreen) {
  const int size = 64;
  const Environment env = functionEnvironment([](glm::dvec3 d) {
    return glm::vec3(float(0.5 + 0.5 * d.x), float(0.5 + 0.5 * d.y), float(0.5 - 0.5 * d.z)) * 2.0f;
  });
  const glm::vec4 base(0.8f, 0.3f, 0.2f, 1.0f);
  Material textured = material(1.0f, 1.0f, base);
  textured.metallic_roughness_texture.image = 0;
  const Image rgb = constantImage({255, 128, 0});  // 128/255 = 0.502
  const Audit a = renderAudit(sphereScene(textured, env, {rgb}), pbrSettings(), orthoFront(), size, size);
  const Audit b = renderAudit(sphereScene(material(0.0f, 128.0f / 255.0f, base), env), pbrSettings(), orthoFront(), size, size);
  Material swapped = textured;
  const Image bgr = constantImage({0, 0, 255});
  const Audit c = renderAudit(sphereScene(swapped, env, {bgr}), pbrSettings(), orthoFront(), size, size);
  const Audit d = renderAudit(sphereScene(material(1.0f, 0.0f, base), env), pbrSettings(), orthoFront(), size, size);
  double ab = 0.0, cd = 0.0, ac = 0.0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      if (!a.covered(x, y)) continue;
      for (int k = 0; k < 3; ++k) {
        ab = std::max(ab, double(std::abs(a.at(x, y)[k] - b.at(x, y)[k])));
        cd = std::max(cd, double(std::abs(c.at(x, y)[k] - d.at(x, y)[k])));
        ac = std::max(ac, double(std::abs(a.at(x, y)[k] - c.at(x, y)[k])));
      }
    }
  std::printf("[pbr] channels: texture (1, 0.5, 0) vs factors (m 0, r 0.5): %.5f; (0, 0, 1) vs (m 1, r 0): %.5f; the two textures: %.3f\n",
              ab, cd, ac);
  EXPECT_LE(ab, 2e-3);  // an 8-bit texel filtered, against a float factor
  EXPECT_LE(cd, 2e-3);
  EXPECT_GT(ac, 0.1);
}

// ---- Occlusion and emission -----------------------------------------------------------------------

TEST(PbrOcclusion, DimsTheIndirectLightOnlyAndEmissionAdds) {
  const int size = 48;
  const Environment env = functionEnvironment([](glm::dvec3 d) { return glm::vec3(float(0.6 + 0.4 * d.y)); });
  const Material plain = material(0.0f, 0.5f, glm::vec4(0.7f, 0.7f, 0.7f, 1.0f));
  const glm::ivec2 c = pixelOf({0.2, 0.3, std::sqrt(1.0 - 0.13)}, size);
  const glm::vec3 lit = glm::vec3(renderAudit(sphereScene(plain, env), pbrSettings(), orthoFront(), size, size).at(c.x, c.y));
  // Occlusion texel 0.25 (red; green and blue 1 must not count), strength 0.8: the light times
  // 1 + 0.8 (0.25 - 1) = 0.4.
  Material occluded = plain;
  occluded.occlusion_texture.image = 0;
  occluded.occlusion_strength = 0.8f;
  const Image occ = constantImage({64, 255, 255});  // 64/255
  const double ao = 1.0 + 0.8 * (64.0 / 255.0 - 1.0);
  const glm::vec3 dim = glm::vec3(renderAudit(sphereScene(occluded, env, {occ}), pbrSettings(), orthoFront(), size, size).at(c.x, c.y));
  // Emission: factor (0.2, 0.1, 0.05) times KHR_materials_emissive_strength 3, times an sRGB
  // emissive texture of (255, 255, 255), added to the occluded light and not dimmed by it.
  Material glowing = occluded;
  glowing.emissive_factor = glm::vec3(0.2f, 0.1f, 0.05f);
  glowing.emissive_strength = 3.0f;
  glowing.emissive_texture.image = 1;
  const Image white = constantImage({255, 255, 255});
  const glm::vec3 glow =
      glm::vec3(renderAudit(sphereScene(glowing, env, {occ, white}), pbrSettings(), orthoFront(), size, size).at(c.x, c.y));
  // The same emission on a black environment: emission alone.
  const Environment black = functionEnvironment([](glm::dvec3) { return glm::vec3(0.0f); });
  const glm::vec3 alone =
      glm::vec3(renderAudit(sphereScene(glowing, black, {occ, white}), pbrSettings(), orthoFront(), size, size).at(c.x, c.y));
  std::printf("[pbr] occlusion: lit %.4f, occluded %.4f (expected %.4f); emissive %.4f %.4f %.4f over it; alone %.4f %.4f %.4f\n",
              lit.y, dim.y, lit.y * ao, glow.x - dim.x, glow.y - dim.y, glow.z - dim.z, alone.x, alone.y, alone.z);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(dim[k], lit[k] * ao, 2e-3);
    EXPECT_NEAR(glow[k] - dim[k], glowing.emissive_factor[k] * 3.0f, 2e-3);
    EXPECT_NEAR(alone[k], glowing.emissive_factor[k] * 3.0f, 1e-4);
  }
  // emissive_strength scales: 3 against 1.
  Material weaker = glowing;
  weaker.emissive_strength = 1.0f;
  const glm::vec3 weak =
      glm::vec3(renderAudit(sphereScene(weaker, black, {occ, white}), pbrSettings(), orthoFront(), size, size).at(c.x, c.y));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(alone[k], 3.0f * weak[k], 1e-4);
}

// ---- Orientation of the irradiance ------------------------------------------------------------

// An environment bright only toward world +X: a white diffuse sphere seen from +Z is lit on its
// +X side (the right of the picture) and dark on its -X side, through the same lookup rule as
// the cube map (the px face slot is what is seen toward -X).
TEST(PbrIrradiance, LightFromPlusXLightsThePlusXSide) {
  const int size = 64;
  const Environment env = functionEnvironment([](glm::dvec3 d) { return glm::vec3(d.x > 0.7 ? 5.0f : 0.0f); });
  const Audit a = renderAudit(sphereScene(material(0.0f, 1.0f), env), pbrSettings(), orthoFront(), size, size);
  const glm::ivec2 right = pixelOf({0.8, 0.0, 0.6}, size), left = pixelOf({-0.8, 0.0, 0.6}, size);
  const glm::ivec2 top = pixelOf({0.0, 0.8, 0.6}, size), bottom = pixelOf({0.0, -0.8, 0.6}, size);
  const float r = a.at(right.x, right.y).y, l = a.at(left.x, left.y).y;
  const float t = a.at(top.x, top.y).y, b = a.at(bottom.x, bottom.y).y;
  std::printf("[pbr] irradiance from +X: +X side %.4f, -X side %.4f, top %.4f, bottom %.4f\n", r, l, t, b);
  EXPECT_GT(r, 0.3f);
  EXPECT_LT(l, 0.05f * r);
  EXPECT_NEAR(t, b, 0.02f * r);  // symmetric about the X axis
  // A light rotated 180 degrees about +Y (quaternion (0, 1, 0, 0)) turns the bright side over.
  Environment turned = env;
  turned.rotation = glm::dquat(0.0, 0.0, 1.0, 0.0);
  const Audit c = renderAudit(sphereScene(material(0.0f, 1.0f), turned), pbrSettings(), orthoFront(), size, size);
  EXPECT_GT(c.at(left.x, left.y).y, 0.3f);
  EXPECT_LT(c.at(right.x, right.y).y, 0.05f * c.at(left.x, left.y).y);
}

// ---- The NaN audit over every pbr variant ----------------------------------------------------

TEST(PbrNanAudit, EveryVariantAndExtreme) {
  int renders = 0;
  const Environment env = functionEnvironment([](glm::dvec3 d) { return glm::vec3(float(d.y > 0.9 ? 50.0 : 0.2)); });
  const Environment black = functionEnvironment([](glm::dvec3) { return glm::vec3(0.0f); });
  const float nan = std::nanf("");
  Primitive bad = uvSphere(16, 8);
  for (size_t i = 0; i < bad.normals.size(); i += 3) bad.normals[i] = glm::vec3(0.0f);  // zero-length normals
  for (size_t i = 1; i < bad.normals.size(); i += 7) bad.normals[i] = glm::vec3(nan);  // NaN normals
  Primitive colored = uvSphere(16, 8);
  colored.colors0.assign(colored.positions.size(), glm::vec4(0.5f, 1.0f, 0.25f, 1.0f));
  const Image mr = constantImage({0, 255, 255}), occ = constantImage({0, 0, 0}), half = constantImage({128, 128, 255});
  for (int env_case = 0; env_case < 4; ++env_case)
    for (float metallic : {0.0f, 1.0f})
      for (float roughness : {0.0f, 1.0f})
        for (int variant = 0; variant < 4; ++variant) {
          Material m = material(metallic, roughness);
          std::vector<Image> images;
          Primitive prim = variant == 1 ? bad : variant == 2 ? colored
                                                             : uvSphere(16, 8);
          if (variant == 3) {  // every map: metallicRoughness, occlusion 0, emission, a 0.5 normal texel
            images = {mr, occ, half};
            m.metallic_roughness_texture.image = 0;
            m.occlusion_texture.image = 1;
            m.emissive_texture.image = 0;
            m.emissive_factor = glm::vec3(1.0f);
            m.normal_texture.image = 2;
          }
          Scene s = env_case == 3 ? sphereScene(m, std::nullopt, images, prim)
                                  : sphereScene(m, env_case == 0 ? env : black, images, prim);
          if (env_case == 2) {  // the built-in sky
            s.env_kind = EnvKind::BuiltIn;
            s.environment.reset();
          }
          for (AuditOutput out : {AuditOutput::LinearColor, AuditOutput::Reflection}) {
            const Audit a = renderAudit(s, pbrSettings(), orthoFront(), 32, 32, out);
            ++renders;
            EXPECT_EQ(a.nonFinite(), 0) << "env " << env_case << " metallic " << metallic << " roughness " << roughness
                                        << " variant " << variant << " audit " << int(out);
          }
        }
  std::printf("[pbr] NaN audit: %d pbr audit renders, no NaN or Inf pixel\n", renders);
}

// ---- Leave out what a scene does not use --------------------------------------------------------

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

TEST(PbrLeaveOut, WorksheetMirrorsNeedNoPbrData) {
  // The worksheet sample under auto: a perfect mirror; no PBR define, no table, no prefiltered
  // cube, no coefficients computed.
  Scene scene = test::loadSource("samples/worksheet/worksheet.gltf");
  RenderSettings s;  // shading auto
  PrepareInfo info;
  prepareEnvironment(&scene, s, PrepareOptions{}, &info);
  EXPECT_FALSE(info.needs.irradiance_sh || info.needs.brdf_table || info.needs.prefiltered);
  EXPECT_STREQ(info.irradiance, "");
  // (The sample's light carries irradianceCoefficients of its own: read, never computed.)
  EXPECT_TRUE(scene.environment->rough_levels.empty());
  ASSERT_TRUE(test::ensureContext());
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err) && r.setScene(scene, s, &err)) << err;
  for (const ShaderKey& k : r.compiledKeys()) {
    EXPECT_FALSE(k.pbr);
    EXPECT_EQ(k.defines().find("PBR"), std::string::npos);
  }
  EXPECT_EQ(r.brdfTableTexture(), 0u);
  EXPECT_EQ(r.roughEnvironmentTexture(), 0u);
}

TEST(PbrLeaveOut, NoOcclusionOrEmissionCodeWithoutThem) {
  const Environment env = functionEnvironment([](glm::dvec3) { return glm::vec3(0.5f); });
  Scene scene = sphereScene(material(0.0f, 0.5f), env);
  RenderSettings s;  // auto: a rough dielectric is pbr
  PrepareInfo info;
  prepareEnvironment(&scene, s, PrepareOptions{}, &info);
  EXPECT_TRUE(info.needs.irradiance_sh && info.needs.brdf_table && info.needs.prefiltered);
  EXPECT_STREQ(info.irradiance, "projected");
  ASSERT_TRUE(test::ensureContext());
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err) && r.setScene(scene, s, &err)) << err;
  ASSERT_EQ(r.compiledKeys().size(), 2u);  // the sphere and the background quad
  ShaderKey k;
  for (const ShaderKey& c : r.compiledKeys())
    if (c.pbr) k = c;
  EXPECT_TRUE(k.pbr);
  EXPECT_FALSE(k.occlusion_map || k.emissive || k.emissive_map || k.metallic_roughness_map || k.vertex_color);
  const auto u = r.activeUniforms(k);
  EXPECT_TRUE(has(u, "u_brdf_lut"));
  EXPECT_TRUE(has(u, "u_sh[0]"));
  EXPECT_FALSE(has(u, "u_occlusion_map") || has(u, "u_occlusion_strength") || has(u, "u_emissive") ||
               has(u, "u_emissive_map") || has(u, "u_metallic_roughness_map"));
  EXPECT_NE(r.brdfTableTexture(), 0u);
  EXPECT_NE(r.roughEnvironmentTexture(), 0u);
  // With an occlusion map and emission: both defines, their uniforms.
  Material m = material(0.0f, 0.5f);
  m.occlusion_texture.image = 0;
  m.emissive_factor = glm::vec3(1.0f, 0.5f, 0.0f);
  Scene with = sphereScene(m, env, {constantImage({128, 128, 128})});
  prepareEnvironment(&with, s, PrepareOptions{}, &info);
  Renderer r2;
  ASSERT_TRUE(r2.init(&err) && r2.setScene(with, s, &err)) << err;
  ShaderKey k2;
  for (const ShaderKey& c : r2.compiledKeys())
    if (c.pbr) k2 = c;
  EXPECT_TRUE(k2.occlusion_map && k2.emissive && !k2.emissive_map);
  const auto u2 = r2.activeUniforms(k2);
  EXPECT_TRUE(has(u2, "u_occlusion_map") && has(u2, "u_emissive"));
}

}  // namespace
}  // namespace gp
