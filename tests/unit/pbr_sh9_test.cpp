// The nine irradiance coefficients of a cube map (loader/environment/sh9.h), by the definition of
// conventions.md: known answers for a constant sky, the side a single bright face lights, and
// a brute-force integral of E(n) for a smooth sky.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "environment/panorama.h"
#include "environment/sh9.h"
#include "image/srgb.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Six float faces of `size` texels whose radiance is radiance(d) at each texel centre's
// direction d in the cube's frame (GL cube coordinates, normalised).
std::array<Image, 6> cubeOf(int size, const std::function<glm::dvec3(const glm::dvec3&)>& radiance) {
  std::array<Image, 6> faces;
  for (int f = 0; f < 6; ++f) {
    Image& img = faces[size_t(f)] = Image::floats(size, size, 3);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const glm::dvec3 d = glm::normalize(
            cubeFaceDirection(f, -1.0 + (x + 0.5) * 2.0 / size, -1.0 + (y + 0.5) * 2.0 / size));
        const glm::dvec3 l = radiance(d);
        for (int c = 0; c < 3; ++c) img.pixelsf[(size_t(y) * size_t(size) + size_t(x)) * 3 + size_t(c)] = float(l[c]);
      }
  }
  return faces;
}

std::vector<glm::dvec3> testDirections() {
  std::vector<glm::dvec3> dirs;
  for (int i = 0; i < 200; ++i) {  // a Fibonacci sphere
    const double z = 1.0 - (i + 0.5) * 2.0 / 200, r = std::sqrt(1.0 - z * z), phi = i * 2.399963229728653;
    dirs.push_back({r * std::cos(phi), r * std::sin(phi), z});
  }
  return dirs;
}

TEST(Sh9, ConstantRadianceGivesPiTimesItEverywhere) {
  const glm::dvec3 l(0.25, 0.5, 2.0);
  const SH9 sh = projectIrradianceSH(cubeOf(16, [&](const glm::dvec3&) { return l; }));
  for (size_t k = 1; k < 9; ++k) EXPECT_NEAR(glm::length(sh[k]), 0.0, 1e-9) << "coefficient " << k;
  for (const glm::dvec3& n : testDirections()) {
    const glm::dvec3 e = evalIrradianceSH(sh, n);
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(e[c], kPi * l[c], 1e-9 * kPi * l[c]);
  }
}

// 8-bit faces are sRGB-decoded before the projection (linear light).
TEST(Sh9, EightBitFacesAreLinearised) {
  std::array<Image, 6> faces;
  for (Image& img : faces) {
    img.width = img.height = 8;
    img.channels = 3;
    img.srgb = true;
    img.pixels8.assign(8 * 8 * 3, 188);
  }
  const SH9 sh = projectIrradianceSH(faces);
  const glm::dvec3 e = evalIrradianceSH(sh, {0.3, -0.4, 0.5});
  EXPECT_NEAR(e.x, kPi * srgbToLinear(188.0 / 255.0), 1e-9);
  EXPECT_LT(e.x, kPi * 188.0 / 255.0 * 0.8);  // not the encoded value
}

// Only one GL face slot is bright: the irradiance peaks toward that axis of the cube's frame
// and is least toward the opposite one.
TEST(Sh9, OneBrightFaceLightsItsOwnSide) {
  const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int lit = 0; lit < 6; ++lit) {
    std::array<Image, 6> faces = cubeOf(8, [](const glm::dvec3&) { return glm::dvec3(0.0); });
    std::fill(faces[size_t(lit)].pixelsf.begin(), faces[size_t(lit)].pixelsf.end(), 1.0f);
    const SH9 sh = projectIrradianceSH(faces);
    double best = -1.0;
    glm::dvec3 best_dir(0.0);
    for (const glm::dvec3& n : testDirections()) {
      const double e = evalIrradianceSH(sh, n).x;
      if (e > best) best = e, best_dir = n;
    }
    EXPECT_GT(glm::dot(best_dir, axes[lit]), 0.99) << "face slot " << lit;
    const double toward = evalIrradianceSH(sh, axes[lit]).x, away = evalIrradianceSH(sh, -axes[lit]).x;
    EXPECT_NEAR(toward, best, 1e-2 * best) << "face slot " << lit;
    EXPECT_LT(away, 0.1 * toward) << "face slot " << lit;
    for (int other = 0; other < 6; ++other) {
      if (other == lit) continue;
      EXPECT_GT(toward, evalIrradianceSH(sh, axes[other]).x) << lit << " vs " << other;
    }
  }
}

// L(w) = max(0, w.x) (red), max(0, w.y + 0.5 w.z) (green): E(n) integrated by brute force on
// a fine longitude-latitude grid against the nine coefficients. The radiance is not band
// limited, so SH9 cannot be exact; measured: at most 0.72 % of the largest E (red) and 0.77 %
// (green) on 16-texel faces. The bound asserted is 1.5 %; the mirrored sky max(0, -w.x) fails
// it by far (checked below), as does a projection without the band factors.
TEST(Sh9, MatchesABruteForceIntegralOfASmoothSky) {
  auto sky = [](const glm::dvec3& d) {
    return glm::dvec3(std::max(0.0, d.x), std::max(0.0, d.y + 0.5 * d.z), 0.0);
  };
  const SH9 sh = projectIrradianceSH(cubeOf(16, sky));
  const int nt = 180, np = 360;
  std::vector<std::pair<glm::dvec3, double>> grid;  // direction, solid angle
  for (int i = 0; i < nt; ++i)
    for (int j = 0; j < np; ++j) {
      const double t0 = kPi * i / nt, t1 = kPi * (i + 1) / nt, t = 0.5 * (t0 + t1);
      const double p = 2.0 * kPi * (j + 0.5) / np;
      grid.push_back({{std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)},
                      (std::cos(t0) - std::cos(t1)) * 2.0 * kPi / np});
    }
  double worst[2] = {0.0, 0.0}, peak[2] = {0.0, 0.0};
  for (const glm::dvec3& n : testDirections()) {
    glm::dvec3 truth(0.0);
    for (const auto& [w, omega] : grid) truth += sky(w) * std::max(0.0, glm::dot(n, w)) * omega;
    const glm::dvec3 e = evalIrradianceSH(sh, n);
    for (int c = 0; c < 2; ++c) {
      worst[c] = std::max(worst[c], std::abs(e[c] - truth[c]));
      peak[c] = std::max(peak[c], truth[c]);
    }
    // The mirrored sky lights the other side: far off.
    if (n.x > 0.7) {
      EXPECT_GT(truth.x, 3.0 * evalIrradianceSH(sh, {-n.x, n.y, n.z}).x);
    }
  }
  // The quadrature itself: E(+x) of the red sky is the integral of cos^2 over a hemisphere.
  glm::dvec3 e_x(0.0);
  for (const auto& [w, omega] : grid) e_x += sky(w) * std::max(0.0, w.x) * omega;
  EXPECT_NEAR(e_x.x, 2.0 * kPi / 3.0, 1e-3);
  EXPECT_LT(worst[0], 0.015 * peak[0]) << "red: " << worst[0] / peak[0];
  EXPECT_LT(worst[1], 0.015 * peak[1]) << "green: " << worst[1] / peak[1];
  std::printf("SH9 error, largest / peak: red %.4f green %.4f\n", worst[0] / peak[0], worst[1] / peak[1]);
}

TEST(Sh9, ADegenerateDirectionGivesTheMean) {
  const SH9 sh = projectIrradianceSH(cubeOf(8, [](const glm::dvec3& d) { return glm::dvec3(d.x + 1.0); }));
  const glm::dvec3 e0 = evalIrradianceSH(sh, glm::dvec3(0.0));
  const glm::dvec3 en = evalIrradianceSH(sh, glm::dvec3(NAN, 0.0, 0.0));
  EXPECT_NEAR(e0.x, kPi, 1e-3);  // the mean of E is pi times the mean radiance (1)
  EXPECT_EQ(e0, en);
}

}  // namespace
}  // namespace gp
