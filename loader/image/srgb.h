// The sRGB transfer functions (IEC 61966-2-1), in float or double. The CPU reference
// renderer (viewer/reference) keeps its own copy on purpose: it checks this code.
#pragma once

#include <cmath>

namespace gp {

template <typename T>
T srgbToLinear(T c) {
  return c <= T(0.04045) ? c / T(12.92) : std::pow((c + T(0.055)) / T(1.055), T(2.4));
}

template <typename T>
T linearToSrgb(T l) {
  return l <= T(0.0031308) ? l * T(12.92) : T(1.055) * std::pow(l, T(1) / T(2.4)) - T(0.055);
}

}  // namespace gp
