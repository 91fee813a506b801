// The GL path against the CPU reference renderer: the built-in sky (shader vs. its C++
// port) and the samples, part by part, at stated tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "gl_support.h"
#include "image/metrics.h"
#include "orientation_cases.h"
#include "reference/cpu_renderer.h"

namespace gp {
namespace {

int encode(double l) {
  l = std::clamp(l, 0.0, 1.0);
  const double e = l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
  return int(std::lround(e * 255.0));
}

CameraPose lookAlong(glm::dvec3 dir, glm::dvec3 up) { return test::lookAlong(glm::dvec3(0.0), dir, up, 0.5, 10.0); }

// preview.frag's builtinEnvironment and builtinEnvironmentReference are one function in two
// languages: the background of the built-in sky, looked at through a narrow camera in many
// directions (sky, horizon, both checker shades of the ground, the sun), must agree.
TEST(ReferenceAgreement, BuiltinSkyMatchesTheShader) {
  ASSERT_TRUE(test::ensureContext());
  Scene scene = test::loadSource("tests/data/orientation/orientation.gltf", "none");
  scene.env_kind = EnvKind::BuiltIn;
  scene.environment.reset();
  scene.instances.clear();
  RenderSettings s = test::worksheetSettings();
  s.part = 2;
  int checked = 0;
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.5, 0.6, 0.62));
  std::vector<glm::dvec3> dirs = {sun, {0, 1, 0.001}, {1, 0.3, 0.2}, {-0.4, 0.05, -1}};
  for (int i = 0; i < 24; ++i) {
    const double az = 2.0 * 3.14159265358979 * (i + 0.37) / 24.0;
    dirs.push_back({std::cos(az), -0.1 - 0.035 * i, std::sin(az)});
  }
  for (const glm::dvec3& d0 : dirs) {
    const glm::dvec3 d = glm::normalize(d0);
    std::string err;
    const test::Pixels px = test::render(scene, s, lookAlong(d, std::abs(d.y) > 0.99 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)), 5, 5, &err);
    ASSERT_TRUE(err.empty()) << err;
    const glm::dvec3 ref = builtinEnvironmentReference(d);
    const uint8_t* p = px.at(2, 2);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(int(p[c]), encode(ref[c]), 1) << "direction " << d.x << "," << d.y << "," << d.z;
    ++checked;
  }
  EXPECT_EQ(checked, 28);
}

struct Case {
  const char* scene;
  int part;
  double max_rmse;  // in 8-bit levels, sphere and background away from the silhouette
  double min_ssim;
  // The HDR and environment options, which the reference models in double (issue 13).
  float exposure = 0.0f;
  ToneMap tone_map = ToneMap::None;
  double env_rotate_deg = 0.0;
};

// GL at one sample per pixel against the reference at 4 x 4 rays (its default), the
// silhouette band (2 px) left out, 256 x 256. What remains is the mesh's piecewise-linear
// normals against exact ones and GL's trilinear mipmaps against supersampled mip 0.
// Measured on llvmpipe (RMSE in levels / SSIM): worksheet parts 1-4 6.1 / 0.948, 6.2 / 0.950,
// 8.1 / 0.890, 9.3 / 0.853; nissibeach 3.1 / 0.978, 3.2 / 0.979, 4.7 / 0.960, 9.5 / 0.916;
// orientation part 3 4.6 / 0.994. The bounds leave ~40 % headroom; a mirrored lookup
// (x not negated) gives RMSE 37-107 on every case.
class Agreement : public ::testing::TestWithParam<Case> {};

TEST_P(Agreement, GlMatchesTheReferenceAtTheStatedTolerance) {
  ASSERT_TRUE(test::ensureContext());
  const Case c = GetParam();
  const Scene scene = test::loadSource(c.scene);
  const int size = 256;
  std::vector<NamedPose> poses;
  std::string err;
  ASSERT_TRUE(selectCameras(scene, "", 1.0, &poses, &err)) << err;
  RenderSettings s = test::worksheetSettings();
  s.part = c.part;
  s.background.mode = c.part == 1 ? BackgroundMode::Color : BackgroundMode::Env;
  s.exposure = c.exposure;
  s.tone_map = c.tone_map;
  s.env_rotate_deg = c.env_rotate_deg;
  const test::Pixels gl = test::render(scene, s, poses[0].pose, size, size, &err);
  ASSERT_TRUE(err.empty()) << err;
  SphereFit fit;
  ASSERT_TRUE(fitSphere(scene, 1e-3, &fit, &err)) << err;
  ReferenceImage ref;
  ASSERT_TRUE(renderReference(scene, fit, s, poses[0].pose, size, size, 4, &ref, &err)) << err;
  Image a, b;
  a.width = b.width = a.height = b.height = size;
  a.channels = b.channels = 4;
  a.pixels8 = gl.rgba;
  b.pixels8 = ref.rgba;
  const auto mask = makeMask(ref.coverage, size, size, {MaskKind::Band, 2});
  Metrics m;
  ASSERT_TRUE(computeMetrics(a, b, mask, 5.5 / 255.0, &m, &err)) << err;
  std::printf("%s part %d: RMSE %.2f/255, SSIM %.4f, max %.0f/255, %.2f %% over 5/255\n", c.scene, c.part,
              m.rmse * 255.0, m.ssim, m.max_error * 255.0, m.over_percent);
  EXPECT_LT(m.rmse * 255.0, c.max_rmse);
  EXPECT_GT(m.ssim, c.min_ssim);
  // The silhouettes agree: GL's coverage (a transparent-background render) differs from the
  // reference's on fewer pixels than the rim has, i.e. by well under a pixel.
  RenderSettings st = s;
  st.background.mode = BackgroundMode::Transparent;
  const test::Pixels gl_alpha = test::render(scene, st, poses[0].pose, size, size, &err);
  ASSERT_TRUE(err.empty()) << err;
  int differ = 0, inside = 0;
  for (size_t i = 0; i < ref.coverage.size(); ++i) {
    inside += ref.coverage[i] >= 128;
    differ += (ref.coverage[i] >= 128) != (gl_alpha.rgba[i * 4 + 3] >= 128);
  }
  const double rim = 2.0 * std::sqrt(3.14159265358979 * inside);  // perimeter of that disc
  EXPECT_GT(inside, size * size / 8);
  EXPECT_LT(differ, 0.5 * rim);
}

INSTANTIATE_TEST_SUITE_P(
    Samples, Agreement,
    ::testing::Values(Case{"samples/worksheet/worksheet.gltf", 1, 9.0, 0.92},
                      Case{"samples/worksheet/worksheet.gltf", 2, 9.0, 0.92},
                      Case{"samples/worksheet/worksheet.gltf", 3, 12.0, 0.85},
                      Case{"samples/worksheet/worksheet.gltf", 4, 14.0, 0.80},
                      Case{"samples/nissibeach/nissibeach.gltf", 1, 5.0, 0.95},
                      Case{"samples/nissibeach/nissibeach.gltf", 2, 5.0, 0.95},
                      Case{"samples/nissibeach/nissibeach.gltf", 3, 7.0, 0.93},
                      Case{"samples/nissibeach/nissibeach.gltf", 4, 14.0, 0.88},
                      Case{"tests/data/orientation/orientation.gltf", 3, 7.0, 0.98},
                      // --exposure, --tonemap and --env-rotate: the same math on both sides.
                      Case{"samples/worksheet/worksheet.gltf", 2, 9.0, 0.92, 1.0f, ToneMap::Neutral, 0.0},
                      Case{"samples/worksheet/worksheet.gltf", 3, 12.0, 0.85, -1.0f, ToneMap::None, 90.0},
                      Case{"samples/nissibeach/nissibeach.gltf", 2, 5.0, 0.95, 0.0f, ToneMap::None, 120.0},
                      Case{"samples/nissibeach/nissibeach.gltf", 3, 7.0, 0.93, 1.5f, ToneMap::Neutral, 45.0}),
    [](const auto& info) {
      std::string n = info.param.scene;
      n = n.substr(n.rfind('/') + 1);
      n = n.substr(0, n.find('.'));
      n += "_part" + std::to_string(info.param.part);
      if (info.param.exposure != 0.0f || info.param.tone_map != ToneMap::None || info.param.env_rotate_deg != 0.0)
        n += "_hdr" + std::to_string(info.index);
      return n;
    });

}  // namespace
}  // namespace gp
