// PNG encoding: size against time for libdeflate levels 1..12 (the product's pngEncode: one
// Paeth filter for every row, the rows compressed in one call), for libpng's own zlib
// stream at levels 1..9 with the same filter (the product's encoder before libdeflate) and
// for stb_image_write (the one before libpng), on the same pixels, alternating, medians
// with min and max. The pixels are a render's, read from a PNG given on the command line
// (e.g. ./setup.sh render's out/worksheet.png).
//   png_encode_bench IMAGE.png [RUNS]
#include <png.h>

#include <algorithm>
#include <csetjmp>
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

// libpng writing the rows itself through zlib at `level`, Paeth for every row.
bool zlibPng(std::FILE* f, const gp::Image& img, int level) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) return false;
  static const int kTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                               PNG_COLOR_TYPE_RGB_ALPHA};
  const bool ok = [&] {
    if (setjmp(png_jmpbuf(png))) return false;
    png_init_io(png, f);
    png_set_IHDR(png, info, png_uint_32(img.width), png_uint_32(img.height), 8, kTypes[img.channels - 1],
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, level);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
    png_write_info(png, info);
    const size_t row = size_t(img.width) * size_t(img.channels);
    for (int y = 0; y < img.height; ++y) png_write_row(png, img.pixels8.data() + size_t(y) * row);
    png_write_end(png, nullptr);
    return true;
  }();
  png_destroy_write_struct(&png, &info);
  return ok;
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
  constexpr int kDeflateLevels = 12, kZlibLevels = 9;
  for (int level = 1; level <= kDeflateLevels; ++level)
    series.push_back({"libdeflate level " + std::to_string(level) + (level == 1 ? " (shipped)" : ""), {}, 0});
  for (int level = 1; level <= kZlibLevels; ++level)
    series.push_back({"libpng + zlib level " + std::to_string(level) + (level == 3 ? " (before)" : ""), {}, 0});
  series.push_back({"stb_image_write (level 8, best of 5 filters per row)", {}, 0});
  for (int r = 0; r < runs; ++r)
    for (size_t s = 0; s < series.size(); ++s) {
      const auto t0 = std::chrono::steady_clock::now();
      size_t bytes = 0;
      const int level = int(s < kDeflateLevels ? s + 1 : s - kDeflateLevels + 1);
      if (s < kDeflateLevels + kZlibLevels) {
        std::FILE* f = std::tmpfile();
        std::string reason;
        const bool ok = s < kDeflateLevels
                            ? gp::codec::pngEncode(f, img.width, img.height, img.channels, img.pixels8.data(), level, &reason)
                            : zlibPng(f, img, level);
        if (!ok) {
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
