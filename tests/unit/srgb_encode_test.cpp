// encodeSrgb8 (loader/image/srgb.h), the supersampled resolve's sRGB encode by table, gives
// the byte of lround(linearToSrgb(l) * 255) in float for every float l checked: all those
// within 65 536 ulps of each of the 255 points where the byte changes (the exact sRGB
// transition, in double; the float expression changes within a few ulps of it, and only there
// could its rounding make it go down as l grows), a stride of every 61st float over [0, 1],
// and the edges (0, 1, below 0, above 1, NaN, infinities, denormals).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "image/srgb.h"

namespace gp {
namespace {

TEST(SrgbEncode, TheTableGivesThePowExpressionsByte) {
  long checked = 0, wrong = 0;
  auto check = [&](float l) {
    ++checked;
    if (encodeSrgb8(l) != encodeSrgb8ByPow(l) && ++wrong <= 5)
      ADD_FAILURE() << "l = " << l << ": table " << int(encodeSrgb8(l)) << ", powf " << int(encodeSrgb8ByPow(l));
  };
  const uint32_t one = std::bit_cast<uint32_t>(1.0f);
  for (int k = 0; k < 255; ++k) {
    const uint32_t at = std::bit_cast<uint32_t>(float(srgbToLinear((k + 0.5) / 255.0)));
    for (uint32_t b = at > 65536 ? at - 65536 : 0; b <= at + 65536 && b <= one; ++b) check(std::bit_cast<float>(b));
  }
  for (uint32_t b = 0; b <= one; b += 61) check(std::bit_cast<float>(b));
  for (float l : {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, 1e-45f, 1e-38f, std::numeric_limits<float>::infinity(),
                  -std::numeric_limits<float>::infinity()})
    check(l);
  EXPECT_EQ(encodeSrgb8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(wrong, 0) << "of " << checked;
  EXPECT_GT(checked, 40000000);
  // The byte goes through every value.
  EXPECT_EQ(encodeSrgb8(0.5f), encodeSrgb8ByPow(0.5f));
  EXPECT_EQ(encodeSrgb8(0.5f), 188);
}

// The mip levels' encode (srgbRoundedEncoder: round to nearest, threshold k at the linear
// value of (k + 0.5) / 255) gives, for every float near each threshold and a stride of the
// others, the count of thresholds at or below it, found by a search over all 255; both
// encoders read one bucket and make one comparison (no bucket holds two thresholds).
TEST(SrgbEncode, TheRoundedEncoderCountsTheThresholdsBelow) {
  std::array<float, 255> t{};
  for (int k = 0; k < 255; ++k) t[size_t(k)] = float(srgbToLinear((double(k) + 0.5) / 255.0));
  const ThresholdEncoder& e = srgbRoundedEncoder();
  long checked = 0, wrong = 0;
  auto check = [&](float l) {
    ++checked;
    const int want = l > 0.0f ? int(std::upper_bound(t.begin(), t.end(), std::min(l, 1.0f)) - t.begin()) : 0;
    if (e(l) != want && ++wrong <= 5) ADD_FAILURE() << "l = " << l << ": " << int(e(l)) << ", search " << want;
  };
  const uint32_t one = std::bit_cast<uint32_t>(1.0f);
  for (float at : t)
    for (uint32_t b = std::bit_cast<uint32_t>(at) - 4096; b <= std::bit_cast<uint32_t>(at) + 4096; ++b) check(std::bit_cast<float>(b));
  for (uint32_t b = 0; b <= one; b += 997) check(std::bit_cast<float>(b));
  for (float l : {0.0f, 1.0f, 2.0f, -1.0f, 1e-45f}) check(l);
  EXPECT_EQ(wrong, 0) << "of " << checked;
  EXPECT_EQ(e(1.0f), 255);
  EXPECT_TRUE(e.oneStep());
  EXPECT_TRUE(srgbResolveEncoder().oneStep());
}

}  // namespace
}  // namespace gp
