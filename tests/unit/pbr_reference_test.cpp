// The CPU reference's glTF metallic-roughness integrator (viewer/reference: integratePbr):
// the white furnace, against brute-force quadrature of the same BRDF, and its sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "environment/brdf.h"
#include "reference/cpu_renderer.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The integral of f(v, l) (n.l) radiance(l) over the hemisphere of n = +Z by a midpoint grid
// in (cos theta, phi), plus the mirror term of roughness 0 (the test's own formula: F(n.v)
// of the exact mixing times the radiance of the reflection).
template <class Radiance>
glm::dvec3 quadrature(const Radiance& radiance, const glm::dvec3& v, const PbrPoint& m, int nt = 1200, int np = 480) {
  const glm::dvec3 n(0, 0, 1);
  glm::dvec3 sum(0.0);
  for (int i = 0; i < nt; ++i) {
    const double ct = (i + 0.5) / nt, st = std::sqrt(1.0 - ct * ct);
    for (int j = 0; j < np; ++j) {
      const double p = 2.0 * kPi * (j + 0.5) / np;
      const glm::dvec3 l(st * std::cos(p), st * std::sin(p), ct);
      sum += pbrBrdf(n, v, l, m) * ct * radiance(l);
    }
  }
  sum *= (1.0 / nt) * (2.0 * kPi / np);
  if (m.roughness == 0.0) {
    const double s = std::pow(1.0 - v.z, 5.0);
    const glm::dvec3 f = (1.0 - m.metallic) * (0.04 + 0.96 * s) + m.metallic * (m.base_color + (1.0 - m.base_color) * s);
    sum += f * radiance(glm::dvec3(-v.x, -v.y, v.z));
  }
  return sum;
}

glm::dvec3 viewAt(double NdotV) { return {std::sqrt(1.0 - NdotV * NdotV), 0.0, NdotV}; }

// A uniform white environment. A white metal reflects at most what falls on it (never above
// 1 before any tone mapping): its value is the GGX directional albedo, 1 for the mirror and
// 1 - mu ln((1 + mu) / mu) at roughness 1 (mu = n.v). A white dielectric by the
// specification's exact mixing (fresnel_mix: the diffuse weighted by 1 - F(v.h), the
// specular by F(v.h)) is not energy-conserving at grazing views: near normal incidence it
// stays within 1, but at n.v = 0.3 the model itself (the quadrature) gives up to 1.15 and at
// n.v = 0.1 up to 1.55 (roughness 0: the mirror term's F(n.v) is large while the diffuse
// directions keep 1 - F(v.h) near 0.96). The estimate (--spp 256, the default) matches the
// quadrature: measured within 0.005 for n.v >= 0.3 and 0.018 at n.v = 0.1; the white
// dielectric at normal incidence reaches 1.0017 (the model: 1.0017 by quadrature).
TEST(PbrReference, WhiteFurnace) {
  auto white = [](const glm::dvec3&) { return glm::dvec3(1.0); };
  double worst = 0.0, worst_grazing = 0.0, brightest_metal = 0.0, brightest_dielectric_normal = 0.0;
  for (double metallic : {0.0, 1.0})
    for (double r : {0.0, 0.25, 0.5, 0.75, 1.0})
      for (double nv : {1.0, 0.7, 0.3, 0.1}) {
        const PbrPoint m{glm::dvec3(1.0), metallic, r};
        const glm::dvec3 v = viewAt(nv);
        const double truth = quadrature(white, v, m).x;
        for (uint64_t seed : {1u, 2u, 3u}) {
          const glm::dvec3 e = integratePbr(white, {0, 0, 1}, v, m, kDefaultPbrSpp, seed);
          const std::string what = "metallic " + std::to_string(metallic) + " roughness " + std::to_string(r) +
                                   " n.v " + std::to_string(nv);
          EXPECT_NEAR(e.x, truth, nv < 0.2 ? 0.02 : 0.008) << what;
          EXPECT_DOUBLE_EQ(e.x, e.y);
          if (metallic == 1.0) {
            EXPECT_LE(e.x, 1.0 + 1e-9) << what;
            brightest_metal = std::max(brightest_metal, e.x);
          } else if (nv == 1.0) {
            EXPECT_LE(e.x, 1.0 + 4e-3) << what;
            brightest_dielectric_normal = std::max(brightest_dielectric_normal, e.x);
          }
          (nv < 0.2 ? worst_grazing : worst) = std::max(nv < 0.2 ? worst_grazing : worst, std::abs(e.x - truth));
        }
        if (metallic == 1.0) {
          EXPECT_LE(truth, 1.0 + 1e-9);
          if (r == 0.0) {
            EXPECT_NEAR(truth, 1.0, 1e-12);
          } else if (r == 1.0) {
            EXPECT_NEAR(truth, 1.0 - nv * std::log((1.0 + nv) / nv), 2e-4);
          }
        } else {
          EXPECT_GT(truth, 0.95);  // almost all light comes back
          if (nv == 1.0) {
            EXPECT_LE(truth, 1.0 + 2e-3);
          }
        }
      }
  std::printf(
      "furnace: |MIS - quadrature| %.4f (n.v >= 0.3), %.4f (n.v 0.1); brightest metal %.6f, "
      "dielectric at normal incidence %.6f\n",
      worst, worst_grazing, brightest_metal, brightest_dielectric_normal);
}

// A sky lit from above with a bright band, a coloured base: the estimate converges to the
// quadrature (MIS is unbiased), for the dielectric, the metal and a half-metal.
TEST(PbrReference, MatchesQuadratureUnderASky) {
  auto sky = [](const glm::dvec3& l) {
    const double band = std::exp(-std::pow((l.x - 0.5) / 0.15, 2.0));
    return glm::dvec3(0.2 + 3.0 * band, 0.3 + std::max(0.0, l.z), 0.5);
  };
  for (double metallic : {0.0, 0.5, 1.0})
    for (double r : {0.0, 0.3, 0.7})
      for (double nv : {0.9, 0.4}) {
        const PbrPoint m{glm::dvec3(0.8, 0.4, 0.2), metallic, r};
        const glm::dvec3 v = viewAt(nv);
        const glm::dvec3 truth = quadrature(sky, v, m);
        glm::dvec3 mean(0.0);
        for (uint64_t seed = 0; seed < 8; ++seed) mean += integratePbr(sky, {0, 0, 1}, v, m, 1024, seed) / 8.0;
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(mean[c], truth[c], 0.01 * std::max(truth[c], 0.1))
              << "metallic " << metallic << " roughness " << r << " n.v " << nv << " channel " << c;
      }
}

// The exact mixing of Appendix B: the diffuse part uses the dielectric's Fresnel
// (0.04 + 0.96 (1 - v.h)^5), the specular part the mix of both Fresnels; metallic 1 has no
// diffuse part and a metal's specular colour is its base colour at normal incidence.
TEST(PbrReference, BrdfIsTheSpecificationsMix) {
  const glm::dvec3 n(0, 0, 1), v = glm::normalize(glm::dvec3(0.3, 0.0, 1.0)), l = glm::normalize(glm::dvec3(-0.2, 0.4, 1.0));
  const glm::dvec3 h = glm::normalize(v + l);
  const double s = std::pow(1.0 - glm::dot(v, h), 5.0), alpha = 0.25;
  const double spec = brdf::D_GGX(h.z, alpha) * brdf::V_SmithGGXCorrelated(v.z, l.z, alpha);
  const glm::dvec3 base(0.9, 0.5, 0.1);
  for (double metallic : {0.0, 0.3, 1.0}) {
    const glm::dvec3 f = pbrBrdf(n, v, l, {base, metallic, 0.5});
    const glm::dvec3 dielectric = (1.0 - (0.04 + 0.96 * s)) * base / kPi + (0.04 + 0.96 * s) * spec;
    const glm::dvec3 metal = (base + (1.0 - base) * s) * spec;
    const glm::dvec3 expect = glm::mix(dielectric, metal, metallic);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], expect[c], 1e-12) << metallic;
  }
  EXPECT_EQ(pbrBrdf(n, v, glm::dvec3(0, 0, -1), {base, 0.0, 0.5}), glm::dvec3(0.0));  // below the horizon
}

// No NaN or infinity for the extreme materials, grazing and backward views, and a black sky.
TEST(PbrReference, FiniteEverywhere) {
  auto black = [](const glm::dvec3&) { return glm::dvec3(0.0); };
  auto white = [](const glm::dvec3&) { return glm::dvec3(1.0); };
  for (double metallic : {0.0, 1.0})
    for (double r : {0.0, 1e-4, 1.0})
      for (const glm::dvec3& v : {viewAt(1.0), viewAt(1e-9), glm::dvec3(0.6, 0.0, -0.8)}) {
        const PbrPoint m{glm::dvec3(1.0), metallic, r};
        const glm::dvec3 e = integratePbr(white, {0, 0, 1}, v, m, 16, 7);
        for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(e[c])) << metallic << " " << r;
        EXPECT_EQ(integratePbr(black, {0, 0, 1}, v, m, 16, 7), glm::dvec3(0.0));
      }
}

}  // namespace
}  // namespace gp

// The command line: --renderer cpu --shading pbr renders the samples; --spp is refused by
// name (exit 5) where the reference draws the worksheet path (an explicit --part, --shading
// worksheet, or auto on a perfect mirror); what the reference does not model in pbr is refused
// by name too.
#include "run_cli.h"

namespace gp {
namespace {

using test::CliResult;
using test::runCli;

std::string sample(const std::string& name) { return std::string(GP_SOURCE_DIR) + "/samples/pbr/" + name; }
std::string outPng(const std::string& name) { return std::string(GP_BINARY_DIR) + "/pbr-reference-" + name + ".png"; }

TEST(PbrReferenceCli, RendersAndRefusesSppWhereItCannotApply) {
  CliResult r = runCli("render " + sample("pbr_metal_r050.gltf") + " --renderer cpu --shading pbr --spp 16 --size 24 --ssaa 1 -o " +
                       outPng("ok"));
  EXPECT_EQ(r.code, 0) << r.output;
  for (const std::string& opts : {std::string("--shading worksheet"), std::string("--part 3"), std::string("")}) {
    const std::string scene = opts.empty() ? "pbr_metal_r000.gltf" : "pbr_metal_r050.gltf";  // auto: a mirror
    r = runCli("render " + sample(scene) + " --renderer cpu " + opts + " --spp 16 --size 24 --ssaa 1 -o " + outPng("spp"));
    EXPECT_EQ(r.code, 5) << opts << ": " << r.output;
    EXPECT_NE(r.output.find("--spp"), std::string::npos) << r.output;
  }
}

TEST(PbrReferenceCli, RefusesWhatItDoesNotModelByName) {
  const std::string dir = std::string(GP_BINARY_DIR) + "/pbr-reference-textured";
  std::filesystem::create_directories(dir);
  // The metal sample with an occlusion texture (any image: the refusal comes first).
  std::ifstream in(sample("pbr_metal_r050.gltf"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "\"materials\": [";
  const size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(text.find('{', at) + 1, "\"occlusionTexture\": {\"index\": 0},");
  const size_t images = text.find("\"images\"");
  ASSERT_NE(images, std::string::npos);
  text.insert(images, "\"textures\": [{\"source\": 0}],\n  ");
  for (const char* f : {"sphere.bin", "studio_px.png", "studio_nx.png", "studio_py.png", "studio_ny.png", "studio_pz.png",
                        "studio_nz.png"})
    std::filesystem::copy_file(sample(f), dir + "/" + f, std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir + "/occluded.gltf") << text;
  const CliResult r = runCli("render " + dir + "/occluded.gltf --renderer cpu --shading pbr --size 24 --ssaa 1 -o " + outPng("occ"));
  EXPECT_EQ(r.code, 5) << r.output;
  EXPECT_NE(r.output.find("materials[0].occlusionTexture"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gp
