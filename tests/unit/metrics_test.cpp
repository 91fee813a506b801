// Error metrics of loader/image/metrics.h on known cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "image/metrics.h"

namespace gp {
namespace {

Image solid(int w, int h, int channels, uint8_t v) {
  Image img;
  img.width = w;
  img.height = h;
  img.channels = channels;
  img.pixels8.assign(size_t(w) * size_t(h) * size_t(channels), v);
  if (channels == 4)
    for (size_t i = 3; i < img.pixels8.size(); i += 4) img.pixels8[i] = 255;
  return img;
}

// A textured image: a smooth pattern that keeps away from 0 and 255.
Image pattern(int w, int h) {
  Image img = solid(w, h, 3, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        img.pixels8[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] =
            uint8_t(128 + 60 * std::sin(0.3 * x + c) * std::cos(0.2 * y));
  return img;
}

TEST(Metrics, IdenticalImages) {
  const Image a = pattern(40, 30);
  Metrics m;
  std::string err;
  ASSERT_TRUE(computeMetrics(a, a, {}, 5.5 / 255.0, &m, &err)) << err;
  EXPECT_EQ(m.rmse, 0.0);
  EXPECT_TRUE(std::isinf(m.psnr));
  EXPECT_EQ(m.max_error, 0.0);
  EXPECT_EQ(m.over_pixels, 0);
  EXPECT_DOUBLE_EQ(m.ssim, 1.0);
  EXPECT_EQ(m.counted_pixels, 40 * 30);
}

TEST(Metrics, ConstantOffsetGivesAnalyticValues) {
  // Every channel differs by 20 levels: RMSE = 20/255, PSNR = 20 log10(255/20).
  const Image a = solid(32, 32, 3, 100), b = solid(32, 32, 3, 120);
  Metrics m;
  std::string err;
  ASSERT_TRUE(computeMetrics(a, b, {}, 5.5 / 255.0, &m, &err)) << err;
  EXPECT_NEAR(m.rmse, 20.0 / 255.0, 1e-12);
  EXPECT_NEAR(m.psnr, 20.0 * std::log10(255.0 / 20.0), 1e-9);
  EXPECT_NEAR(m.max_error, 20.0 / 255.0, 1e-12);
  EXPECT_EQ(m.over_pixels, 32 * 32);
  EXPECT_DOUBLE_EQ(m.over_percent, 100.0);
  // Flat images: no variance, so SSIM is the luminance term alone,
  // (2 mx my + C1) / (mx^2 + my^2 + C1).
  const double mx = 100.0 / 255.0, my = 120.0 / 255.0, c1 = 1e-4;
  EXPECT_NEAR(m.ssim, (2 * mx * my + c1) / (mx * mx + my * my + c1), 1e-9);
}

TEST(Metrics, OffsetOnTextureKeepsStructure) {
  // y = x + d: the contrast-structure term is exactly 1, so SSIM is the mean luminance
  // term, below 1 but close to it for a small offset; a noisier copy scores lower.
  const Image a = pattern(64, 64);
  Image b = a;
  for (auto& v : b.pixels8) v = uint8_t(v + 10);
  Metrics off;
  std::string err;
  ASSERT_TRUE(computeMetrics(a, b, {}, 5.5 / 255.0, &off, &err)) << err;
  EXPECT_LT(off.ssim, 1.0);
  EXPECT_GT(off.ssim, 0.98);
  EXPECT_NEAR(off.rmse, 10.0 / 255.0, 1e-12);
  EXPECT_EQ(off.over_pixels, 64 * 64);
}

TEST(Metrics, ThresholdPassesAnExactStep) {
  const Image a = solid(8, 8, 3, 100), b = solid(8, 8, 3, 105), c = solid(8, 8, 3, 106);
  Metrics m;
  std::string err;
  ASSERT_TRUE(computeMetrics(a, b, {}, 5.5 / 255.0, &m, &err));
  EXPECT_EQ(m.over_pixels, 0);
  ASSERT_TRUE(computeMetrics(a, c, {}, 5.5 / 255.0, &m, &err));
  EXPECT_EQ(m.over_pixels, 64);
}

TEST(Metrics, NoiseLowersSsim) {
  const Image a = pattern(64, 64);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  double last = 1.0;
  for (double sigma : {2.0, 8.0, 24.0}) {
    Image b = a;
    for (auto& v : b.pixels8) v = uint8_t(std::clamp(v + sigma * noise(rng), 0.0, 255.0));
    Metrics m;
    std::string err;
    ASSERT_TRUE(computeMetrics(a, b, {}, 5.5 / 255.0, &m, &err)) << err;
    EXPECT_LT(m.ssim, last) << "sigma " << sigma;
    EXPECT_GT(m.ssim, 0.0);
    last = m.ssim;
  }
  EXPECT_LT(last, 0.7);
}

TEST(Metrics, AlphaIsNotCounted) {
  Image a = solid(16, 16, 4, 50), b = solid(16, 16, 4, 50);
  for (size_t i = 3; i < b.pixels8.size(); i += 4) b.pixels8[i] = 0;
  Metrics m;
  std::string err;
  ASSERT_TRUE(computeMetrics(a, b, {}, 5.5 / 255.0, &m, &err));
  EXPECT_EQ(m.rmse, 0.0);
}

TEST(Metrics, SizeMismatchIsAnError) {
  Metrics m;
  std::string err;
  EXPECT_FALSE(computeMetrics(solid(8, 8, 3, 0), solid(8, 9, 3, 0), {}, 0.02, &m, &err));
  EXPECT_NE(err.find("8x8 differs from 8x9"), std::string::npos) << err;
}

// A disc of coverage 255 inside, 0 outside, partial on a one-pixel rim.
std::vector<uint8_t> disc(int w, int h, double r) {
  std::vector<uint8_t> c(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double d = std::hypot(x + 0.5 - w / 2.0, y + 0.5 - h / 2.0);
      c[size_t(y) * size_t(w) + size_t(x)] = uint8_t(std::clamp(r - d + 0.5, 0.0, 1.0) * 255.0 + 0.5);
    }
  return c;
}

TEST(Metrics, MasksSelectSphereBackgroundAndBand) {
  const int w = 64, h = 64;
  const auto cov = disc(w, h, 20.0);
  const auto sphere = makeMask(cov, w, h, {MaskKind::Sphere, 0});
  const auto background = makeMask(cov, w, h, {MaskKind::Background, 0});
  const auto band = makeMask(cov, w, h, {MaskKind::Band, 3});
  ASSERT_EQ(sphere.size(), size_t(w * h));
  int ns = 0, nb = 0, nband = 0;
  for (size_t i = 0; i < sphere.size(); ++i) {
    EXPECT_NE(sphere[i] != 0, background[i] != 0);
    ns += sphere[i] != 0;
    nb += background[i] != 0;
    nband += band[i] != 0;
  }
  EXPECT_NEAR(ns, 3.14159 * 400, 40);
  // Centre and corner are far from the rim; a pixel on the rim and one 3 px away are not.
  EXPECT_TRUE(band[size_t(32 * w + 32)]);
  EXPECT_TRUE(band[0]);
  EXPECT_FALSE(band[size_t(32 * w + 32 + 20)]);
  EXPECT_FALSE(band[size_t(32 * w + 32 + 23)]);
  EXPECT_TRUE(band[size_t(32 * w + 32 + 26)]);
  EXPECT_LT(nband, ns + nb);

  // Errors only on the rim: the band mask leaves them out, the full image does not.
  Image a = solid(w, h, 3, 100), b = a;
  for (size_t i = 0; i < cov.size(); ++i)
    if (cov[i] > 0 && cov[i] < 255) b.pixels8[i * 3] = 200;
  Metrics full, banded;
  std::string err;
  ASSERT_TRUE(computeMetrics(a, b, {}, 5.5 / 255.0, &full, &err));
  ASSERT_TRUE(computeMetrics(a, b, band, 5.5 / 255.0, &banded, &err)) << err;
  EXPECT_GT(full.over_pixels, 0);
  EXPECT_EQ(banded.over_pixels, 0);
  EXPECT_EQ(banded.rmse, 0.0);
  EXPECT_EQ(banded.counted_pixels, nband);
}

TEST(Metrics, ParsesMaskSpecs) {
  MaskSpec s;
  EXPECT_TRUE(parseMaskSpec("band:12", &s));
  EXPECT_EQ(s.kind, MaskKind::Band);
  EXPECT_EQ(s.band, 12);
  EXPECT_TRUE(parseMaskSpec("sphere", &s));
  EXPECT_EQ(s.kind, MaskKind::Sphere);
  EXPECT_FALSE(parseMaskSpec("band:", &s));
  EXPECT_FALSE(parseMaskSpec("band:x", &s));
  EXPECT_FALSE(parseMaskSpec("ring", &s));
}

TEST(Metrics, CoverageComesFromAlpha) {
  Image a = solid(4, 4, 4, 10);
  a.pixels8[3] = 0;
  const auto c = coverageFromAlpha(a);
  ASSERT_EQ(c.size(), 16u);
  EXPECT_EQ(c[0], 0);
  EXPECT_EQ(c[1], 255);
  EXPECT_TRUE(coverageFromAlpha(solid(4, 4, 3, 10)).empty());
}

TEST(Metrics, TimingSummaryIsMedianMinMax) {
  const TimingSummary odd = summarizeTimings({5.0, 1.0, 9.0});
  EXPECT_EQ(odd.count, 3u);
  EXPECT_EQ(odd.median, 5.0);
  EXPECT_EQ(odd.min, 1.0);
  EXPECT_EQ(odd.max, 9.0);
  // An even count takes the mean of the middle two.
  EXPECT_EQ(summarizeTimings({4.0, 1.0, 3.0, 10.0}).median, 3.5);
  const TimingSummary none = summarizeTimings({});
  EXPECT_EQ(none.count, 0u);
  EXPECT_EQ(none.median, 0.0);
}

}  // namespace
}  // namespace gp
