#include "image/mipmaps.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "image/srgb.h"

namespace gp {
namespace {

// The source texels of each destination texel along one side of n texels: the exact box
// of destination texel i, [i n / m, (i + 1) n / m), over the source.
struct Taps {
  int first = 0, count = 0;
  float w[3] = {0, 0, 0};
};

std::vector<Taps> tapsFor(int n) {
  const int m = std::max(1, n / 2);
  std::vector<Taps> taps(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) {
    Taps& t = taps[size_t(i)];
    if (n == 1) {
      t = {0, 1, {1, 0, 0}};
    } else if (n % 2 == 0) {
      t = {2 * i, 2, {0.5f, 0.5f, 0}};
    } else {
      const float inv = 1.0f / float(n);
      t = {2 * i, 3, {float(m - i) * inv, float(m) * inv, float(i + 1) * inv}};
    }
  }
  return taps;
}

// 8-bit sRGB to linear. The encode back is srgbRoundedEncoder (image/srgb.h): rounded to
// nearest by thresholds.
struct SrgbTables {
  std::array<float, 256> to_linear{};
  SrgbTables() {
    for (int k = 0; k < 256; ++k) to_linear[size_t(k)] = float(srgbToLinear(double(k) / 255.0));
  }
};

const SrgbTables& srgbTables() {
  static const SrgbTables tables;
  return tables;
}

enum class Role { Srgb,
                  Plain,
                  NormalXyz };

uint8_t encodeUnit(float v) { return uint8_t(std::clamp(v * 255.0f + 0.5f, 0.0f, 255.0f)); }

using Decode = std::array<std::array<float, 256>, 4>;
using Roles = std::array<Role, 4>;

// One averaged texel back to 8 bits by its channels' roles (a normal renormalised first).
inline void encodeTexel(float* v, int ch, const Roles& role, const ThresholdEncoder& srgb, uint8_t* o) {
  if (ch >= 3 && role[0] == Role::NormalXyz) {
    const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (len > 1e-6f) {
      v[0] /= len, v[1] /= len, v[2] /= len;
    } else {
      v[0] = 0.0f, v[1] = 0.0f, v[2] = 1.0f;
    }
  }
  for (int c = 0; c < ch; ++c) {
    switch (role[size_t(c)]) {
      case Role::Srgb: o[c] = srgb(v[c]); break;
      case Role::NormalXyz: o[c] = encodeUnit(v[c] * 0.5f + 0.5f); break;
      case Role::Plain: o[c] = encodeUnit(v[c]); break;
    }
  }
}

// Both sides even (every level of a power-of-two image but the last ones): 2 x 2 texels of
// weight 1/4, added in the general loop's order, so the result is the same to the bit, with
// the channel count known at compile time (1.5 to 2.5 times as fast here for sRGB colour and
// plain data; the 2048 x 2048 RGB level measured 26-56 ms against 58-84 ms, and 12-17 ms
// against 31-34 ms).
template <int CH>
void halveEven(const Image& src, const Decode& decode, const Roles& role, Image* dst, int first_column = 0) {
  const size_t row_in = size_t(src.width) * CH, row_out = size_t(dst->width) * CH;
  const ThresholdEncoder& srgb = srgbRoundedEncoder();
  for (int j = 0; j < dst->height; ++j) {
    const uint8_t* p0 = src.pixels8.data() + size_t(2 * j) * row_in;
    const uint8_t* p1 = p0 + row_in;
    uint8_t* o = dst->pixels8.data() + size_t(j) * row_out;
    for (int i = first_column; i < dst->width; ++i) {
      float v[CH];
      const size_t k = size_t(2 * i) * CH;
      for (int c = 0; c < CH; ++c) {
        const std::array<float, 256>& d = decode[size_t(c)];
        float acc = 0.25f * d[p0[k + size_t(c)]];
        acc += 0.25f * d[p0[k + CH + size_t(c)]];
        acc += 0.25f * d[p1[k + size_t(c)]];
        acc += 0.25f * d[p1[k + CH + size_t(c)]];
        v[c] = acc;
      }
      encodeTexel(v, CH, role, srgb, o + size_t(i) * CH);
    }
  }
}

// The even-sides loop for sRGB colour of three or four channels (alpha plain), the roles fixed:
// the same operations as halveEven in the same order, so the same bytes (tests/unit/
// mipmaps_test.cpp), each texel's bytes written at once. halveEven's store of each channel
// through a uint8_t pointer, which may alias the tables and the encoder, has them read again
// for every channel; here 1.3 times as fast (2048 x 2048 RGBA: 11.1-11.4 ms against
// 15.1-15.3 ms, four alternating runs).
template <int CH>
void halveEvenSrgb(const Image& src, Image* dst) {
  static_assert(CH == 3 || CH == 4);
  const std::array<float, 256>& lin = srgbTables().to_linear;
  const ThresholdEncoder& srgb = srgbRoundedEncoder();
  const size_t row_in = size_t(src.width) * CH, row_out = size_t(dst->width) * CH;
  for (int j = 0; j < dst->height; ++j) {
    const uint8_t* p0 = src.pixels8.data() + size_t(2 * j) * row_in;
    const uint8_t* p1 = p0 + row_in;
    uint8_t* o = dst->pixels8.data() + size_t(j) * row_out;
    for (int i = 0; i < dst->width; ++i, p0 += 2 * CH, p1 += 2 * CH, o += CH) {
      uint8_t px[4];
      for (int c = 0; c < 3; ++c) {
        float acc = 0.25f * lin[p0[c]];
        acc += 0.25f * lin[p0[CH + c]];
        acc += 0.25f * lin[p1[c]];
        acc += 0.25f * lin[p1[CH + c]];
        px[c] = srgb(acc);
      }
      if constexpr (CH == 4) {
        // The Plain role's decode, k / 255, as halveImage's table holds it.
        float acc = 0.25f * (float(p0[3]) / 255.0f);
        acc += 0.25f * (float(p0[CH + 3]) / 255.0f);
        acc += 0.25f * (float(p1[3]) / 255.0f);
        acc += 0.25f * (float(p1[CH + 3]) / 255.0f);
        px[3] = encodeUnit(acc);
      }
      std::memcpy(o, px, CH);
    }
  }
}

// The even-sides loop for data averaged in linear form (every role but sRGB colour), four
// destination texels at a time in SSE2 (x86-64's baseline): the same operations as halveEven
// in the same order (each decode is the table's own expression, k / 255 or k * (2 / 255) - 1,
// the four weighted texels added left to right, the normal's length and divisions, the
// truncating encode), so the same bytes (tests/unit/mipmaps_test.cpp checks them against the
// general loop); the texels past the last group of four take halveEven. `normal`: the first
// three channels are NormalXyz, the fourth Plain; else all Plain. Returns false where there is
// no SSE2 build (then halveEven does it all).
template <int CH>
bool halveEvenLinear(const Image& src, bool normal, Image* dst, int* done) {
#if defined(__SSE2__)
  static_assert(CH == 1 || CH == 2 || CH == 4);
  const size_t row_in = size_t(src.width) * CH, row_out = size_t(dst->width) * CH;
  const int groups = dst->width / 4;
  const __m128 quarter = _mm_set1_ps(0.25f), k255 = _mm_set1_ps(255.0f), half = _mm_set1_ps(0.5f);
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f), two_255 = _mm_set1_ps(2.0f / 255.0f);
  const __m128i byte = _mm_set1_epi32(255);
  // Channel c of the four texels whose bytes start at bit `shift` of each 32-bit lane.
  auto channel = [&](__m128i lanes, int shift) { return _mm_cvtepi32_ps(_mm_and_si128(_mm_srli_epi32(lanes, shift), byte)); };
  auto decode = [&](__m128 k, bool xyz) { return xyz ? _mm_sub_ps(_mm_mul_ps(k, two_255), one) : _mm_div_ps(k, k255); };
  auto encode = [&](__m128 v) {  // encodeUnit: clamp(v * 255 + 0.5, 0, 255), truncated
    const __m128 x = _mm_min_ps(_mm_max_ps(_mm_add_ps(_mm_mul_ps(v, k255), half), zero), k255);
    return _mm_cvttps_epi32(x);
  };
  for (int j = 0; j < dst->height; ++j) {
    const uint8_t* rows[2] = {src.pixels8.data() + size_t(2 * j) * row_in, src.pixels8.data() + size_t(2 * j + 1) * row_in};
    uint8_t* o = dst->pixels8.data() + size_t(j) * row_out;
    for (int g = 0; g < groups; ++g) {
      // Per row, the left and right source texels of four destination texels, one texel a
      // 32-bit lane (CH 2: both in one lane, right in the upper half).
      __m128i left[2], right[2];
      for (int r = 0; r < 2; ++r) {
        const uint8_t* p = rows[r] + size_t(8 * g) * CH;
        if constexpr (CH == 4) {
          const __m128 a = _mm_castsi128_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
          const __m128 b = _mm_castsi128_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)));
          left[r] = _mm_castps_si128(_mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0)));
          right[r] = _mm_castps_si128(_mm_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1)));
        } else if constexpr (CH == 2) {
          left[r] = right[r] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
        } else {
          const __m128i w = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), _mm_setzero_si128());
          const __m128 lo = _mm_castsi128_ps(_mm_unpacklo_epi16(w, _mm_setzero_si128()));
          const __m128 hi = _mm_castsi128_ps(_mm_unpackhi_epi16(w, _mm_setzero_si128()));
          left[r] = _mm_castps_si128(_mm_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0)));
          right[r] = _mm_castps_si128(_mm_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1)));
        }
      }
      const int right_shift = CH == 2 ? 16 : 0;
      __m128 v[4];
      for (int c = 0; c < CH; ++c) {
        const bool xyz = normal && c < 3;
        __m128 acc = _mm_mul_ps(quarter, decode(channel(left[0], 8 * c), xyz));
        acc = _mm_add_ps(acc, _mm_mul_ps(quarter, decode(channel(right[0], right_shift + 8 * c), xyz)));
        acc = _mm_add_ps(acc, _mm_mul_ps(quarter, decode(channel(left[1], 8 * c), xyz)));
        acc = _mm_add_ps(acc, _mm_mul_ps(quarter, decode(channel(right[1], right_shift + 8 * c), xyz)));
        v[c] = acc;
      }
      if (normal && CH == 4) {
        const __m128 len = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(v[0], v[0]), _mm_mul_ps(v[1], v[1])),
                                                  _mm_mul_ps(v[2], v[2])));
        const __m128 ok = _mm_cmpgt_ps(len, _mm_set1_ps(1e-6f));
        for (int c = 0; c < 3; ++c) {
          const __m128 unit = _mm_div_ps(v[c], len), fallback = c == 2 ? one : zero;
          v[c] = _mm_or_ps(_mm_and_ps(ok, unit), _mm_andnot_ps(ok, fallback));
          v[c] = _mm_add_ps(_mm_mul_ps(v[c], half), half);
        }
      }
      // Back to bytes: channel c of texel t at byte t * CH + c.
      __m128i packed = encode(v[0]);
      for (int c = 1; c < CH; ++c) packed = _mm_or_si128(packed, _mm_slli_epi32(encode(v[c]), 8 * c));
      uint8_t* out = o + size_t(4 * g) * CH;
      if constexpr (CH == 4) {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out), packed);
      } else {
        alignas(16) uint32_t lanes[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lanes), packed);
        for (int t = 0; t < 4; ++t) std::memcpy(out + t * CH, &lanes[t], CH);
      }
    }
  }
  *done = 4 * groups;
  return true;
#else
  (void)src, (void)normal, (void)dst, (void)done;
  return false;
#endif
}

}  // namespace

Image halveImage(const Image& src, MipFilter filter) { return detail::halveImage(src, filter, true); }

Image detail::halveImage(const Image& src, MipFilter filter, bool even_fast_path) {
  const int ch = src.channels;
  Image dst;
  dst.width = std::max(1, src.width / 2);
  dst.height = std::max(1, src.height / 2);
  dst.channels = ch;
  dst.srgb = src.srgb;
  dst.first_channel = src.first_channel;
  const std::vector<Taps> tx = tapsFor(src.width), ty = tapsFor(src.height);
  const bool is_float = src.isFloat();
  // What each channel holds.
  Roles role{Role::Plain, Role::Plain, Role::Plain, Role::Plain};
  if (!is_float && filter == MipFilter::SrgbColor)
    for (int c = 0; c < (ch >= 3 ? 3 : 1); ++c) role[size_t(c)] = Role::Srgb;
  if (!is_float && filter == MipFilter::NormalMap && ch >= 3) role = {Role::NormalXyz, Role::NormalXyz, Role::NormalXyz, Role::Plain};
  // Per channel: 8-bit value to the value averaged.
  Decode decode{};
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 256; ++k)
      decode[size_t(c)][size_t(k)] = role[size_t(c)] == Role::Srgb        ? srgbTables().to_linear[size_t(k)]
                                     : role[size_t(c)] == Role::NormalXyz ? float(k) * (2.0f / 255.0f) - 1.0f
                                                                          : float(k) / 255.0f;
  const size_t row_in = size_t(src.width) * size_t(ch), row_out = size_t(dst.width) * size_t(ch);
  if (is_float) dst.pixelsf.resize(row_out * size_t(dst.height));
  else dst.pixels8.resize(row_out * size_t(dst.height));
  if (even_fast_path && !is_float && src.width % 2 == 0 && src.height % 2 == 0) {
    // Linear data and normal maps of one, two or four channels: four texels at a time (SSE2),
    // the columns past the last group of four by halveEven.
    const bool normal = role[0] == Role::NormalXyz, linear = role[0] != Role::Srgb;
    if (!linear && ch == 3) {
      halveEvenSrgb<3>(src, &dst);
      return dst;
    }
    if (!linear && ch == 4) {
      halveEvenSrgb<4>(src, &dst);
      return dst;
    }
    int done = 0;
    const bool simd = linear && (ch == 1   ? halveEvenLinear<1>(src, normal, &dst, &done)
                                 : ch == 2 ? halveEvenLinear<2>(src, normal, &dst, &done)
                                 : ch == 4 ? halveEvenLinear<4>(src, normal, &dst, &done)
                                           : false);
    // Without it normal maps stay on the general loop: the scalar even loop measured slower for them.
    if (simd || !normal) {
      switch (ch) {
        case 1: halveEven<1>(src, decode, role, &dst, done); return dst;
        case 2: halveEven<2>(src, decode, role, &dst, done); return dst;
        case 3: halveEven<3>(src, decode, role, &dst, done); return dst;
        case 4: halveEven<4>(src, decode, role, &dst, done); return dst;
        default: break;
      }
    }
  }
  std::vector<float> line(row_in), acc(row_out);
  const ThresholdEncoder& srgb = srgbRoundedEncoder();
  for (int j = 0; j < dst.height; ++j) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    const Taps& vy = ty[size_t(j)];
    for (int a = 0; a < vy.count; ++a) {
      const size_t y = size_t(vy.first + a);
      if (is_float) {
        std::copy_n(src.pixelsf.begin() + std::ptrdiff_t(y * row_in), row_in, line.begin());
      } else {
        const uint8_t* p = src.pixels8.data() + y * row_in;
        for (size_t x = 0; x < size_t(src.width); ++x)
          for (int c = 0; c < ch; ++c) line[x * size_t(ch) + size_t(c)] = decode[size_t(c)][p[x * size_t(ch) + size_t(c)]];
      }
      const float wy = vy.w[a];
      for (int i = 0; i < dst.width; ++i) {
        const Taps& vx = tx[size_t(i)];
        float* out = acc.data() + size_t(i) * size_t(ch);
        for (int b = 0; b < vx.count; ++b) {
          const float w = wy * vx.w[b];
          const float* in = line.data() + size_t(vx.first + b) * size_t(ch);
          for (int c = 0; c < ch; ++c) out[c] += w * in[c];
        }
      }
    }
    if (is_float) {
      std::copy(acc.begin(), acc.end(), dst.pixelsf.begin() + std::ptrdiff_t(size_t(j) * row_out));
      continue;
    }
    uint8_t* o = dst.pixels8.data() + size_t(j) * row_out;
    for (int i = 0; i < dst.width; ++i)
      encodeTexel(acc.data() + size_t(i) * size_t(ch), ch, role, srgb, o + size_t(i) * size_t(ch));
  }
  return dst;
}

std::vector<Image> mipChain(const Image& level0, MipFilter filter) {
  std::vector<Image> levels;
  const Image* prev = &level0;
  while (prev->width > 1 || prev->height > 1) {
    levels.push_back(halveImage(*prev, filter));
    prev = &levels.back();
  }
  return levels;
}

bool alphaChannelFits(const Image& level0, const AlphaChannel& alpha) {
  const Image* a = alpha.image;
  auto whole = [](const Image& img) {
    return !img.isFloat() && img.pixels8.size() == size_t(img.width) * size_t(img.height) * size_t(img.channels);
  };
  return a && whole(level0) && whole(*a) && (level0.channels == 3 || level0.channels == 4) &&
         a->width == level0.width && a->height == level0.height && alpha.channel >= 0 && alpha.channel < a->channels;
}

UploadLevels uploadLevels(const Image& level0, MipFilter filter, bool chain, const AlphaChannel& alpha) {
  UploadLevels out;
  const Image* a = alpha.image;
  if (a && !alphaChannelFits(level0, alpha))
    throw std::invalid_argument("uploadLevels: the alpha channel's image does not match level 0");
  if (a || uploadChannels(level0.channels, level0.isFloat()) != level0.channels) {
    Image& w = out.widened;
    w.width = level0.width;
    w.height = level0.height;
    w.channels = 4;
    w.srgb = level0.srgb;
    w.level = level0.level;
    w.first_channel = level0.first_channel;
    const size_t n = size_t(level0.width) * size_t(level0.height);
    // Room for the whole texture, its chain's bytes and some slack, first touched only as far
    // as level 0: once uploaded and freed, this block can take the storage the GL driver
    // allocates for the next texture of its size (llvmpipe allocates a texture's levels in
    // one block from the same heap, then zeroes it), on pages already faulted in, where a
    // fresh block costs a page fault per 4 KiB (docs/performance.md, "`--shading pbr` against
    // Part 4").
    size_t bytes = n * 4;
    for (int lw = level0.width, lh = level0.height; chain && (lw > 1 || lh > 1);) {
      lw = std::max(1, lw / 2), lh = std::max(1, lh / 2);
      bytes += (size_t(lw) * size_t(lh) * 4 + 63) / 64 * 64;
    }
    w.pixels8.reserve(bytes + (size_t(64) << 10));
    w.pixels8.resize(n * 4);
    const uint8_t* s = level0.pixels8.data();
    uint8_t* d = w.pixels8.data();
    // The alpha: the other image's channel, else 255 (one byte read in place for every texel).
    static const uint8_t kOpaque = 255;
    const uint8_t* from = a ? a->pixels8.data() + alpha.channel : &kOpaque;
    const size_t step = size_t(level0.channels), a_step = a ? size_t(a->channels) : 0;
    for (size_t p = 0; p < n; ++p, s += step, d += 4, from += a_step) {
      d[0] = s[0];
      d[1] = s[1];
      d[2] = s[2];
      d[3] = *from;
    }
  }
  if (chain) out.below = mipChain(out.level0(level0), filter);
  return out;
}

}  // namespace gp
