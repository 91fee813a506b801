#include "image/srgb.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace gp {
namespace {

// The expression the resolve's table stands for.
uint8_t encodeByPow(float l) { return uint8_t(std::lround(linearToSrgb(l) * 255.0f)); }

// threshold[k]: the smallest float l with encodeByPow(l) > k. Positive floats are ordered as
// their bit patterns: a binary search over [0, 1]'s.
std::array<float, 255> powThresholds() {
  std::array<float, 255> t{};
  const uint32_t one = std::bit_cast<uint32_t>(1.0f);
  for (int k = 0; k < 255; ++k) {
    uint32_t lo = 0, hi = one;  // encodeByPow(1) = 255 > k
    while (lo < hi) {
      const uint32_t mid = lo + (hi - lo) / 2;
      if (encodeByPow(std::bit_cast<float>(mid)) > k) hi = mid;
      else lo = mid + 1;
    }
    t[size_t(k)] = std::bit_cast<float>(lo);
  }
  return t;
}

}  // namespace

ThresholdEncoder::ThresholdEncoder(const std::array<float, 255>& thresholds) {
  std::copy(thresholds.begin(), thresholds.end(), threshold_.begin());
  threshold_[255] = 2.0f;  // never reached below 1
  for (int b = 0; b <= kBuckets; ++b) {
    const float lo = float(b) / float(kBuckets), hi = float(b + 1) / float(kBuckets);
    const auto first = std::upper_bound(thresholds.begin(), thresholds.end(), lo);
    start_[size_t(b)] = uint8_t(first - thresholds.begin());
    inside_[size_t(b)] = threshold_[start_[size_t(b)]];
    // The thresholds inside the bucket, after its start: at most one for the one step.
    if (std::lower_bound(thresholds.begin(), thresholds.end(), hi) - first > 1) one_step_ = false;
  }
}

uint8_t ThresholdEncoder::slow(float l, int k) const {
  while (k < 255 && l >= threshold_[size_t(k)]) ++k;
  return uint8_t(k);
}

const ThresholdEncoder& srgbRoundedEncoder() {
  static const ThresholdEncoder e = [] {
    std::array<float, 255> t{};
    for (int k = 0; k < 255; ++k) t[size_t(k)] = float(srgbToLinear((double(k) + 0.5) / 255.0));
    return ThresholdEncoder(t);
  }();
  return e;
}

const ThresholdEncoder& srgbResolveEncoder() {
  static const ThresholdEncoder e(powThresholds());
  return e;
}

uint8_t encodeSrgb8ByPow(float l) { return l > 0.0f ? encodeByPow(l < 1.0f ? l : 1.0f) : 0; }

}  // namespace gp
