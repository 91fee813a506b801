// gltf-preview-webp.so: the EXT_texture_webp decoder over libwebp, opened only for files
// with WebP images (codec_modules.h). The header is read with WebPGetFeatures; the decode
// writes into a buffer sized from it, after the pixels limit is checked.
#include <webp/decode.h>

#include <new>

#include "codec_modules.h"

namespace gp::detail {
namespace {

const char* statusName(VP8StatusCode s) {
  switch (s) {
    case VP8_STATUS_OUT_OF_MEMORY: return "out of memory";
    case VP8_STATUS_INVALID_PARAM: return "invalid parameter";
    case VP8_STATUS_BITSTREAM_ERROR: return "bitstream error";
    case VP8_STATUS_UNSUPPORTED_FEATURE: return "unsupported feature";
    case VP8_STATUS_SUSPENDED: return "suspended";
    case VP8_STATUS_USER_ABORT: return "user abort";
    case VP8_STATUS_NOT_ENOUGH_DATA: return "not enough data";
    default: return "error";
  }
}

bool header(const uint8_t* data, size_t size, int* width, int* height, int* channels, std::string* reason) {
  WebPBitstreamFeatures f;
  const VP8StatusCode s = WebPGetFeatures(data, size, &f);
  if (s != VP8_STATUS_OK) {
    *reason = statusName(s);
    return false;
  }
  if (f.has_animation) {
    *reason = "animated WebP is not a texture";
    return false;
  }
  if (f.width <= 0 || f.height <= 0) {
    *reason = "the image has no pixels";
    return false;
  }
  *width = f.width;
  *height = f.height;
  *channels = f.has_alpha ? 4 : 3;
  return true;
}

bool decode(const uint8_t* data, size_t size, uint64_t max_pixels, int* width, int* height, int* channels,
            std::vector<uint8_t>* pixels, std::string* reason) {
  int w = 0, h = 0, c = 0;
  if (!header(data, size, &w, &h, &c, reason)) return false;
  if (uint64_t(w) * uint64_t(h) > max_pixels) {
    *reason = "image is " + std::to_string(w) + "x" + std::to_string(h) + " pixels, over the pixels limit of " +
              std::to_string(max_pixels) + " (raise it with --limit pixels=N)";
    return false;
  }
  std::vector<uint8_t> out;
  try {
    out.resize(size_t(w) * size_t(h) * size_t(c));
  } catch (const std::bad_alloc&) {
    *reason = "out of memory";
    return false;
  }
  const int stride = w * c;
  const uint8_t* ok = c == 4 ? WebPDecodeRGBAInto(data, size, out.data(), out.size(), stride)
                             : WebPDecodeRGBInto(data, size, out.data(), out.size(), stride);
  if (!ok) {
    *reason = "libwebp cannot decode the image";
    return false;
  }
  *width = w;
  *height = h;
  *channels = c;
  *pixels = std::move(out);
  return true;
}

}  // namespace
}  // namespace gp::detail

extern "C" __attribute__((visibility("default"))) const gp::detail::WebpApi* gp_webp_api() {
  static const gp::detail::WebpApi api = {gp::detail::WebpApi::module.version, gp::detail::header, gp::detail::decode};
  return &api;
}
