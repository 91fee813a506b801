// libFuzzer target: the image layer alone, as the loader runs it: the header probe, then
// the decode under the pixels limit (PNG through libpng, JPEG through libjpeg-turbo,
// Radiance HDR and EXR through the OpenImageIO module when GP_OIIO_MODULE names it).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "image/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  gp::ImageProbe probe;
  std::string err;
  if (!gp::probeImage(bytes, "images[0]", &probe, &err)) return 0;
  gp::Image image;
  // The limit a decode gets: far below the default, so that one input stays small.
  if (gp::decodeImage(bytes, "images[0]", &image, &err, 1u << 20)) {
    const size_t expected = size_t(image.width) * size_t(image.height) * size_t(image.channels);
    // A decode that disagrees with its own header, or returns a short buffer, is a bug.
    if (image.width != probe.width || image.height != probe.height || image.channels != probe.channels ||
        (image.isFloat() ? image.pixelsf.size() : image.pixels8.size()) != expected) {
      std::fprintf(stderr, "fuzz_image: probe %dx%dx%d, decode %dx%dx%d (%zu values)\n", probe.width, probe.height,
                   probe.channels, image.width, image.height, image.channels,
                   image.isFloat() ? image.pixelsf.size() : image.pixels8.size());
      __builtin_trap();
    }
  } else if (!image.pixels8.empty() || !image.pixelsf.empty()) {
    std::fprintf(stderr, "fuzz_image: a failed decode left pixels behind (%s)\n", err.c_str());
    __builtin_trap();
  }
  return 0;
}
