// PNG encoding: size against time for zlib levels 1..9 (libpng, one Paeth filter for every
// row, as the product writes) and for stb_image_write (the encoder before libpng), on
// the same pixels, alternating, medians with min and max. The pixels are a render's, read
// from a PNG given on the command line (e.g. ./setup.sh render's out/worksheet.png).
//   png_encode_bench IMAGE.png [RUNS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "image/image.h"
#include "image/image_codecs.h"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace {

struct Series {
  std::string name;
  std::vector<double> ms;
  size_t bytes = 0;
};

void appendBytes(void* ctx, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(ctx);
  out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: png_encode_bench IMAGE.png [RUNS]\n");
    return 1;
  }
  const int runs = argc > 2 ? std::atoi(argv[2]) : 15;
  gp::Image img;
  std::string err;
  if (!gp::readImageFile(argv[1], &img, &err) || img.isFloat()) {
    std::fprintf(stderr, "%s\n", err.empty() ? "not an 8-bit image" : err.c_str());
    return 1;
  }
  std::vector<Series> series;
  for (int level = 1; level <= 9; ++level) series.push_back({"libpng level " + std::to_string(level), {}, 0});
  series.push_back({"stb_image_write (level 8, best of 5 filters per row)", {}, 0});
  for (int r = 0; r < runs; ++r)
    for (size_t s = 0; s < series.size(); ++s) {
      const auto t0 = std::chrono::steady_clock::now();
      size_t bytes = 0;
      if (s < 9) {
        std::FILE* f = std::tmpfile();
        std::string reason;
        if (!gp::codec::pngEncode(f, img.width, img.height, img.channels, img.pixels8.data(), int(s) + 1, &reason)) {
          std::fprintf(stderr, "encode failed: %s\n", reason.c_str());
          return 1;
        }
        bytes = size_t(std::ftell(f));
        std::fclose(f);
      } else {
        std::vector<unsigned char> out;
        stbi_write_png_to_func(appendBytes, &out, img.width, img.height, img.channels, img.pixels8.data(),
                               img.width * img.channels);
        bytes = out.size();
      }
      series[s].ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      series[s].bytes = bytes;
    }
  std::printf("%s: %dx%d, %d channels, %d runs each, alternating\n", argv[1], img.width, img.height, img.channels, runs);
  std::printf("| encoder | ms, median (min..max) | bytes |\n|---|---|---|\n");
  for (auto& s : series) {
    std::sort(s.ms.begin(), s.ms.end());
    std::printf("| %s | %.2f (%.2f..%.2f) | %zu |\n", s.name.c_str(), s.ms[s.ms.size() / 2], s.ms.front(), s.ms.back(),
                s.bytes);
  }
  return 0;
}
