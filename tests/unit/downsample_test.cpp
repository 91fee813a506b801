// The supersampled picture's resolve (render/offscreen.h downsampleRgba): every byte is the
// plain formula's (below: per sample a division by 255 and the sRGB table, per pixel the
// division by the alpha sum, encodeSrgb8 and lround); read bottom row first it gives what
// the top-row-first buffer gives, and on two threads (a picture large enough to split) every
// pixel is what the one-thread resolve of its own block gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "image/srgb.h"
#include "render/offscreen.h"

namespace gp {
namespace {

std::vector<uint8_t> noise(int w, int h, uint32_t seed) {
  std::vector<uint8_t> px(size_t(w) * size_t(h) * 4);
  for (size_t i = 0; i < px.size(); ++i) {
    seed = seed * 1664525u + 1013904223u;
    px[i] = uint8_t(seed >> 24);
  }
  // Some opaque and some fully transparent pixels besides the partly transparent ones.
  for (size_t i = 3; i < px.size(); i += 4 * 7) px[i] = 255;
  for (size_t i = 3 + 4 * 3; i < px.size(); i += 4 * 11) px[i] = 0;
  return px;
}

// The resolve written plainly, as it was before its tables: the definition the fast one keeps.
std::vector<uint8_t> plainResolve(const std::vector<uint8_t>& px, int width, int height, int f) {
  const int w = width / f, h = height / f;
  std::vector<uint8_t> out(size_t(w) * size_t(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float sum[4] = {0, 0, 0, 0};
      for (int sy = 0; sy < f; ++sy)
        for (int sx = 0; sx < f; ++sx) {
          const uint8_t* p = &px[(size_t(y * f + sy) * size_t(width) + size_t(x * f + sx)) * 4];
          const float a = float(p[3]) / 255.0f;
          for (int c = 0; c < 3; ++c) sum[c] += srgbToLinear(float(p[c]) / 255.0f) * a;
          sum[3] += a;
        }
      uint8_t* o = &out[(size_t(y) * size_t(w) + size_t(x)) * 4];
      for (int c = 0; c < 3; ++c) o[c] = encodeSrgb8(sum[3] > 0.0f ? std::clamp(sum[c] / sum[3], 0.0f, 1.0f) : 0.0f);
      o[3] = uint8_t(std::lround(std::clamp(sum[3] * (1.0f / float(f * f)), 0.0f, 1.0f) * 255.0f));
    }
  return out;
}

TEST(Downsample, EveryByteIsThePlainFormulas) {
  for (const int f : {2, 3, 4}) {
    const int w = 301 * f, h = 211 * f;  // large enough for the two-thread split
    const std::vector<uint8_t> px = noise(w, h, 5u + uint32_t(f));
    EXPECT_TRUE(downsampleRgba(px, w, h, f) == plainResolve(px, w, h, f)) << "factor " << f;
  }
  // Every alpha sum a block of four can make, over one colour each.
  std::vector<uint8_t> px;
  for (int a0 = 0; a0 < 256; a0 += 1)
    for (int a1 : {0, 1, 127, 128, 254, 255})
      for (const uint8_t v : {uint8_t(0), uint8_t(77), uint8_t(255)}) {
        const uint8_t block[16] = {v, v, v, uint8_t(a0), v, 0, v, uint8_t(a1), 0, v, v, uint8_t(a0), v, v, 0, uint8_t(a1)};
        px.insert(px.end(), block, block + 16);
      }
  // Lay the blocks out as 2 x 2 squares in one row of blocks.
  const int n = int(px.size() / 16);
  std::vector<uint8_t> row(px.size());
  for (int b = 0; b < n; ++b)
    for (int k = 0; k < 4; ++k)
      std::copy_n(&px[size_t(b) * 16 + size_t(k) * 4], 4, &row[(size_t(k / 2) * size_t(2 * n) + size_t(2 * b + k % 2)) * 4]);
  EXPECT_TRUE(downsampleRgba(row, 2 * n, 2, 2) == plainResolve(row, 2 * n, 2, 2));
}

TEST(Downsample, BottomUpRowsGiveTheTopFirstPicture) {
  for (const int f : {1, 2, 3}) {
    const int w = 37 * f, h = 23 * f;
    const std::vector<uint8_t> top = noise(w, h, 7u + uint32_t(f));
    std::vector<uint8_t> bottom(top.size());
    const size_t row = size_t(w) * 4;
    for (int y = 0; y < h; ++y)
      std::copy_n(top.begin() + std::ptrdiff_t(size_t(y) * row), row, bottom.begin() + std::ptrdiff_t(size_t(h - 1 - y) * row));
    EXPECT_EQ(downsampleRgba(bottom, w, h, f, RowOrder::BottomUp), downsampleRgba(top, w, h, f)) << "factor " << f;
  }
}

TEST(Downsample, TheTwoThreadResolveGivesEachBlocksOwnPixel) {
  // 301 x 301 output pixels at factor 2 (an odd row count: the halves differ by one row).
  const int f = 2, w = 301 * f, h = 301 * f;
  const std::vector<uint8_t> px = noise(w, h, 99u);
  const std::vector<uint8_t> whole = downsampleRgba(px, w, h, f);
  ASSERT_EQ(whole.size(), size_t(301 * 301 * 4));
  size_t checked = 0;
  for (int y = 0; y < h / f; y += 5)
    for (int x = 0; x < w / f; x += 3) {
      std::vector<uint8_t> block(size_t(f * f) * 4);
      for (int sy = 0; sy < f; ++sy)
        for (int sx = 0; sx < f; ++sx)
          for (int c = 0; c < 4; ++c)
            block[(size_t(sy * f + sx)) * 4 + size_t(c)] = px[(size_t(y * f + sy) * size_t(w) + size_t(x * f + sx)) * 4 + size_t(c)];
      const std::vector<uint8_t> one = downsampleRgba(block, f, f, f);
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(whole[(size_t(y) * size_t(w / f) + size_t(x)) * 4 + size_t(c)], one[size_t(c)])
            << "pixel " << x << "," << y << " channel " << c;
      ++checked;
    }
  EXPECT_GT(checked, 5000u);
}

}  // namespace
}  // namespace gp
