// Internal to loader/: the security-maintained decoders and encoders behind image.h.
// PNG through libpng, JPEG through libjpeg-turbo (TurboJPEG). Each function reports the
// library's own reason in `reason` (without the image's name: image.cpp builds the line).
// A header read decodes no pixel; a decode checks `max_pixels` before it allocates and
// leaves `out` empty on any failure (libpng's longjmp included).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "scene.h"

namespace gp::codec {

struct Header {
  int width = 0, height = 0;
  int channels = 0;  // after the conversions a decode makes: 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
};

bool pngHeader(const uint8_t* data, size_t size, Header* out, std::string* reason);
// `keep`: the run of the decoded channels wanted (keptChannels of them); the others are
// dropped row by row as they are decoded (Image::first_channel says where the kept ones start).
bool pngDecode(const uint8_t* data, size_t size, uint64_t max_pixels, Image* out, std::string* reason,
               ChannelRun keep = {});
// Every row Paeth-filtered, compressed by libdeflate at `level` (0..12); writes to an open
// file, which the caller closes.
bool pngEncode(std::FILE* file, int width, int height, int channels, const uint8_t* pixels, int level,
               std::string* reason);

bool jpegHeader(const uint8_t* data, size_t size, Header* out, std::string* reason);
// `halvings`, when given, asks for the image halved that many times: the decode scales by
// 1/2, 1/4 or 1/8 in the IDCT as far as it can (at most 3) and sets it to how many it did.
bool jpegDecode(const uint8_t* data, size_t size, uint64_t max_pixels, Image* out, std::string* reason,
                int* halvings = nullptr);
bool jpegEncode(std::FILE* file, int width, int height, int channels, const uint8_t* pixels, int quality,
                std::string* reason);

// Channels [first, first + count) of `texels` texels of `channels` channels each, copied to
// `out` packed (count a texel). `out` may be `in` itself: each texel is written at or before
// where it was read.
template <class T>
void pickChannels(const T* in, size_t channels, size_t first, size_t count, size_t texels, T* out) {
  in += first;
  if (count == 1) {
    for (size_t p = 0; p < texels; ++p) out[p] = in[p * channels];
    return;
  }
  for (size_t p = 0; p < texels; ++p)
    for (size_t c = 0; c < count; ++c) out[p * count + c] = in[p * channels + c];
}

// "W x H pixels, over the pixels limit of N": the one wording of the limit.
std::string overPixelsLimit(int width, int height, uint64_t max_pixels);

}  // namespace gp::codec
