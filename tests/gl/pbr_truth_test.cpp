// The GL path's --shading pbr (split sum, prefiltered cube, SH9 irradiance) against its own
// ground truth, the CPU reference's integral of the same BRDF over the environment
// (--renderer cpu --shading pbr), on the ten spheres of samples/pbr: red dielectric and copper
// at roughness 0, 0.25, 0.5, 0.75 and 1. The truth is computed here at a small size
// (96 x 96, --ssaa 2, --spp 128: about 0.5 s a sphere on 2 cores); docs/error-vs-time.md
// ("The ground truth of --shading pbr") has the same comparison at 192 x 192 with
// --ssaa 4 --spp 256 (bench/pbr_sweep.sh) and the cost of the real-time path's knobs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gl_support.h"
#include "loader.h"
#include "plan/environment_prep.h"
#include "reference/cpu_renderer.h"

namespace gp {
namespace {

struct Errors {
  double mean = 0.0;  // mean |GL - truth| over the RGB channels, 8-bit sRGB levels
  double p99 = 0.0;  // 99th percentile of the per-pixel largest channel error
  int pixels = 0;
};

// The comparison over the sphere's pixels whose 5 x 5 neighbourhood the sphere covers fully
// in the truth (the silhouette, where GL draws one sample per pixel and the truth 2 x 2, is
// left out; at this size that also leaves out every pixel of n.v < 0.3, which the bench
// measures at 160 pixels).
Errors compare(const test::Pixels& gl, const ReferenceImage& ref) {
  const int w = gl.width, h = gl.height;
  std::vector<double> worst;
  Errors e;
  double sum = 0.0;
  for (int y = 2; y < h - 2; ++y)
    for (int x = 2; x < w - 2; ++x) {
      bool inside = true;
      for (int j = -2; j <= 2 && inside; ++j)
        for (int i = -2; i <= 2 && inside; ++i) inside = ref.coverage[size_t((y + j) * w + x + i)] == 255;
      if (!inside) continue;
      double px = 0.0, mx = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double err = std::abs(double(gl.at(x, y)[c]) - double(ref.rgba[size_t(y * w + x) * 4 + size_t(c)]));
        px += err / 3.0;
        mx = std::max(mx, err);
      }
      sum += px;
      ++e.pixels;
      worst.push_back(mx);
    }
  if (e.pixels == 0) return e;
  std::sort(worst.begin(), worst.end());
  e.mean = sum / e.pixels;
  e.p99 = worst[size_t(0.99 * double(worst.size() - 1))];
  return e;
}

struct Case {
  const char* file;
  double max_mean;  // 8-bit levels
  double max_p99;
};

// Measured on llvmpipe (mean / 99th percentile of the per-pixel largest channel error, 8-bit
// levels, over 3552 pixels): dielectric r0 1.12 / 8, r0.25 1.10 / 8, r0.5 1.04 / 5, r0.75
// 1.26 / 5, r1 1.53 / 6; copper r0 0.18 / 2, r0.25 2.37 / 8, r0.5 3.66 / 14, r0.75 10.71 / 30,
// r1 11.02 / 38. The rough metals are the split sum's own error (its prefiltered lobe assumes
// n = v = r; docs/error-vs-time.md), not noise: the truth's noise at this quality is about 0.5
// levels mean. Each bound is 1.3 x the measured mean + 0.5 levels and 1.25 x the 99th
// percentile + 3 levels, rounded: headroom for another Mesa's rasterisation, not for another
// model. Tried once each, a wrong BRDF fails: alpha = roughness instead of roughness^2 in the
// prefilter (loader/environment/prefilter.cpp) gives copper r0.25 13.5 / 47 and r0.5 7.9 / 25 and the
// dielectric r0.25 a 99th percentile of 14; F0 = 0.04 for the metal (preview.frag) gives
// 100-120 levels mean on every copper sphere.
class PbrTruth : public ::testing::TestWithParam<Case> {};

TEST_P(PbrTruth, GlPbrMatchesTheIntegralOfTheBrdf) {
  ASSERT_TRUE(test::ensureContext());
  const Case c = GetParam();
  Scene scene = test::loadSource(std::string("samples/pbr/") + c.file);
  ASSERT_TRUE(scene.environment.has_value());
  std::vector<NamedPose> poses;
  std::string err;
  ASSERT_TRUE(selectCameras(scene, "", 1.0, &poses, &err)) << err;
  RenderSettings s;
  s.shading = Shading::Pbr;
  s.background.mode = BackgroundMode::Env;
  s.spp = 128;
  const int size = 96;
  SphereFit fit;
  ASSERT_TRUE(fitSphere(scene, 1e-3, &fit, &err)) << err;
  ReferenceImage ref;
  ASSERT_TRUE(renderReference(scene, fit, s, poses[0].pose, size, size, 2, &ref, &err)) << err;
  // As every front end prepares it (no disk cache): the GGX-prefiltered levels of the light's
  // faces (it has mip 0 only), its own irradiance coefficients, the BRDF table.
  RenderSettings gs = s;
  gs.spp = 0;
  PrepareInfo info;
  prepareEnvironment(&scene, gs, PrepareOptions{}, &info);
  ASSERT_TRUE(info.prefiltered);
  const test::Pixels gl = test::render(scene, gs, poses[0].pose, size, size, &err);
  ASSERT_TRUE(err.empty()) << err;
  const Errors e = compare(gl, ref);
  std::printf("%s: mean %.2f, p99 %.0f (8-bit levels) over %d px\n", c.file, e.mean, e.p99, e.pixels);
  EXPECT_GT(e.pixels, size * size / 4);
  EXPECT_LT(e.mean, c.max_mean);
  EXPECT_LE(e.p99, c.max_p99);
}

INSTANTIATE_TEST_SUITE_P(Samples, PbrTruth,
                         ::testing::Values(Case{"pbr_dielectric_r000.gltf", 2.0, 13},
                                           Case{"pbr_dielectric_r025.gltf", 2.0, 13},
                                           Case{"pbr_dielectric_r050.gltf", 1.9, 9},
                                           Case{"pbr_dielectric_r075.gltf", 2.2, 9},
                                           Case{"pbr_dielectric_r100.gltf", 2.5, 10},
                                           Case{"pbr_metal_r000.gltf", 0.8, 5},
                                           Case{"pbr_metal_r025.gltf", 3.6, 13},
                                           Case{"pbr_metal_r050.gltf", 5.3, 20},
                                           Case{"pbr_metal_r075.gltf", 14.4, 40},
                                           Case{"pbr_metal_r100.gltf", 14.8, 50}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.file;
                           return n.substr(4, n.size() - 9);
                         });

}  // namespace
}  // namespace gp
