// The supersampled picture's resolve (render/offscreen.h downsampleRgba): read bottom row
// first it gives what the top-row-first buffer gives, and on two threads (a picture large
// enough to split) every pixel is what the one-thread resolve of its own block gives.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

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
