// The sRGB transfer functions (IEC 61966-2-1), in float or double. The CPU reference
// renderer (viewer/reference) keeps its own copy on purpose: it checks this code.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace gp {

template <typename T>
T srgbToLinear(T c) {
  return c <= T(0.04045) ? c / T(12.92) : std::pow((c + T(0.055)) / T(1.055), T(2.4));
}

template <typename T>
T linearToSrgb(T l) {
  return l <= T(0.0031308) ? l * T(12.92) : T(1.055) * std::pow(l, T(1) / T(2.4)) - T(0.055);
}

// An 8-bit encode of linear l by thresholds: k for threshold[k - 1] <= l < threshold[k] (0 for
// l <= 0 and NaN, 255 for l >= 1), from a bucket of l (4096 over [0, 1]): the first k the
// bucket can give and the one threshold inside it, both read by the bucket alone, then one
// comparison, so that no load waits on another (sRGB's thresholds are at least 3.0e-4 apart,
// wider than a bucket; the constructor checks it, and with more thresholds in a bucket the
// encode walks them in a loop).
class ThresholdEncoder {
 public:
  explicit ThresholdEncoder(const std::array<float, 255>& thresholds);
  uint8_t operator()(float l) const {
    if (!(l > 0.0f)) return 0;
    if (l >= 1.0f) return 255;
    const size_t b = size_t(l * float(kBuckets));
    if (!one_step_) return slow(l, start_[b]);
    return uint8_t(start_[b] + (l >= inside_[b] ? 1 : 0));
  }
  bool oneStep() const { return one_step_; }  // no bucket holds two thresholds

 private:
  static constexpr int kBuckets = 4096;
  uint8_t slow(float l, int k) const;
  std::array<float, 256> threshold_{};
  std::array<uint8_t, kBuckets + 1> start_{};
  // threshold_[start_[b]]: the bucket's one threshold, or one past it.
  std::array<float, kBuckets + 1> inside_{};
  bool one_step_ = true;
};

// Rounded to nearest in exact arithmetic: threshold[k] = linear((k + 0.5) / 255) (the CPU mip
// levels, loader/image/mipmaps.h).
const ThresholdEncoder& srgbRoundedEncoder();

// lround(linearToSrgb(l) * 255) in float, clamped to [0, 1] (the supersampled resolve): the
// thresholds found once by a binary search over the floats with that expression itself, so
// that the byte is the same for every float as long as the expression does not decrease as l
// grows (tests/unit/srgb_encode_test.cpp checks every float near each threshold, where its
// rounding could make it do so, and a stride of all others).
const ThresholdEncoder& srgbResolveEncoder();
inline uint8_t encodeSrgb8(float l) { return srgbResolveEncoder()(l); }
uint8_t encodeSrgb8ByPow(float l);  // the expression itself, clamped as encodeSrgb8 (for the test)

}  // namespace gp
