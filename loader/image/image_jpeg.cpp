// JPEG through libjpeg-turbo's TurboJPEG API, which keeps libjpeg's longjmp error path
// inside the library: every call returns -1 with a reason, and the handle is destroyed on
// every path. Warnings (corrupt data that libjpeg would paper over with grey) fail the
// decode: an untrusted file gets no half-decoded picture.
#include <turbojpeg.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <vector>

#include "image/image_codecs.h"

namespace gp::codec {
namespace {

struct HandleDeleter {
  void operator()(void* h) const { tjDestroy(h); }
};
using Handle = std::unique_ptr<void, HandleDeleter>;

std::string reasonOf(void* handle) {
  const char* s = tjGetErrorStr2(handle);
  return s && *s ? s : "libjpeg-turbo error";
}

bool header(void* h, const uint8_t* data, size_t size, Header* out, int* pixel_format, std::string* reason) {
  if (size > 0xffffffffu) {
    *reason = "the data is over 4 GB";
    return false;
  }
  int w = 0, ht = 0, subsamp = 0, colorspace = 0;
  if (tjDecompressHeader3(h, data, static_cast<unsigned long>(size), &w, &ht, &subsamp, &colorspace) != 0) {
    *reason = reasonOf(h);
    return false;
  }
  if (w <= 0 || ht <= 0) {
    *reason = "the header has no pixels";
    return false;
  }
  if (colorspace == TJCS_CMYK || colorspace == TJCS_YCCK) {
    *reason = "CMYK and YCCK JPEG images are not supported";
    return false;
  }
  out->width = w;
  out->height = ht;
  out->channels = colorspace == TJCS_GRAY ? 1 : 3;
  *pixel_format = colorspace == TJCS_GRAY ? TJPF_GRAY : TJPF_RGB;
  return true;
}

}  // namespace

bool jpegHeader(const uint8_t* data, size_t size, Header* out, std::string* reason) {
  Handle h(tjInitDecompress());
  if (!h) {
    *reason = "libjpeg-turbo could not start";
    return false;
  }
  int pf = 0;
  return header(h.get(), data, size, out, &pf, reason);
}

bool jpegDecode(const uint8_t* data, size_t size, uint64_t max_pixels, Image* out, std::string* reason,
                int* halvings) {
  Handle h(tjInitDecompress());
  if (!h) {
    *reason = "libjpeg-turbo could not start";
    return false;
  }
  Header hd;
  int pf = 0;
  if (!header(h.get(), data, size, &hd, &pf, reason)) return false;
  if (uint64_t(hd.width) * uint64_t(hd.height) > max_pixels) {
    *reason = overPixelsLimit(hd.width, hd.height, max_pixels);
    return false;
  }
  // Scaled decoding in the IDCT: the largest of 1/2, 1/4, 1/8 that the library offers and
  // that is no smaller than `halvings` asks for.
  int done = 0;
  int w = hd.width, ht = hd.height;
  if (halvings && *halvings > 0) {
    int count = 0;
    const tjscalingfactor* factors = tjGetScalingFactors(&count);
    for (int k = std::min(*halvings, 3); k > 0 && done == 0; --k)
      for (int i = 0; factors && i < count; ++i)
        if (factors[i].num == 1 && factors[i].denom == (1 << k)) {
          w = TJSCALED(hd.width, factors[i]);
          ht = TJSCALED(hd.height, factors[i]);
          done = k;
          break;
        }
  }
  if (halvings) *halvings = done;
  std::vector<uint8_t> pixels(size_t(w) * size_t(ht) * size_t(hd.channels));
  if (tjDecompress2(h.get(), data, static_cast<unsigned long>(size), pixels.data(), w, 0, ht, pf,
                    TJFLAG_STOPONWARNING) != 0) {
    *reason = reasonOf(h.get());
    return false;
  }
  out->width = w;
  out->height = ht;
  out->channels = hd.channels;
  out->pixelsf.clear();
  out->pixels8 = std::move(pixels);
  return true;
}

bool jpegEncode(std::FILE* file, int width, int height, int channels, const uint8_t* pixels, int quality,
                std::string* reason) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4) {
    *reason = "nothing to write";
    return false;
  }
  // JPEG has no alpha: grey+alpha keeps its grey, RGBA its RGB.
  const uint8_t* src = pixels;
  std::vector<uint8_t> grey;
  if (channels == 2) {
    grey.resize(size_t(width) * size_t(height));
    for (size_t i = 0; i < grey.size(); ++i) grey[i] = pixels[2 * i];
    src = grey.data();
  }
  const int pf = channels <= 2 ? TJPF_GRAY : channels == 3 ? TJPF_RGB
                                                           : TJPF_RGBX;
  const int pitch = width * (channels == 2 ? 1 : channels);
  Handle h(tjInitCompress());
  if (!h) {
    *reason = "libjpeg-turbo could not start";
    return false;
  }
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  if (tjCompress2(h.get(), src, width, pitch, height, pf, &buf, &size, channels <= 2 ? TJSAMP_GRAY : TJSAMP_444,
                  quality, TJFLAG_ACCURATEDCT) != 0) {
    *reason = reasonOf(h.get());
    tjFree(buf);
    return false;
  }
  const bool ok = std::fwrite(buf, 1, size, file) == size;
  tjFree(buf);
  if (!ok) *reason = std::strerror(errno);
  return ok;
}

}  // namespace gp::codec
