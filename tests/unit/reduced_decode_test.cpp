// decodeImageReduced (loader/image/image.h): a JPEG decoded at 1/2^k by libjpeg-turbo's scaled
// IDCT comes out at the size of mip level k and close to the box-filtered level; a PNG
// decoded whole and halved is that level exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "image/image.h"
#include "test_files.h"

namespace gp {
namespace {

std::vector<uint8_t> encoded(const std::string& name, int w, int h) {
  std::vector<uint8_t> px(size_t(w) * size_t(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        px[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] =
            uint8_t(128 + 100 * std::sin(0.05 * x * (c + 1)) * std::cos(0.03 * y));
  const std::filesystem::path d = test::scratchDir("reduced-decode", name);
  const std::string path = (d / name).string();
  std::string err;
  EXPECT_TRUE(writeImage(path, w, h, 3, px.data(), &err)) << err;
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

Image halved(Image img, int k, MipFilter filter) {
  for (int i = 0; i < k; ++i) img = halveImage(img, filter);
  return img;
}

TEST(ReducedDecode, JpegDecodesAtTheLevelSizeCloseToTheBoxLevel) {
  const std::vector<uint8_t> bytes = encoded("a.jpg", 256, 128);
  Image full, reduced;
  std::string err;
  ASSERT_TRUE(decodeImage(bytes, "a.jpg", &full, &err)) << err;
  for (int k : {1, 2, 3, 5}) {
    ASSERT_TRUE(decodeImageReduced(bytes, "a.jpg", k, MipFilter::SrgbColor, &reduced, &err)) << err;
    EXPECT_EQ(reduced.width, 256 >> k) << k;
    EXPECT_EQ(reduced.height, 128 >> k) << k;
    const Image box = halved(full, k, MipFilter::SrgbColor);
    ASSERT_EQ(box.pixels8.size(), reduced.pixels8.size());
    double sum = 0;
    for (size_t i = 0; i < box.pixels8.size(); ++i) sum += std::abs(int(box.pixels8[i]) - int(reduced.pixels8[i]));
    EXPECT_LT(sum / double(box.pixels8.size()), 3.0) << "level " << k;
  }
}

TEST(ReducedDecode, PngIsDecodedWholeThenHalved) {
  const std::vector<uint8_t> bytes = encoded("a.png", 100, 60);
  Image full, reduced;
  std::string err;
  ASSERT_TRUE(decodeImage(bytes, "a.png", &full, &err)) << err;
  ASSERT_TRUE(decodeImageReduced(bytes, "a.png", 2, MipFilter::NormalMap, &reduced, &err)) << err;
  const Image box = halved(full, 2, MipFilter::NormalMap);
  EXPECT_EQ(reduced.width, 25);
  EXPECT_EQ(reduced.height, 15);
  EXPECT_EQ(reduced.pixels8, box.pixels8);
}

}  // namespace
}  // namespace gp
