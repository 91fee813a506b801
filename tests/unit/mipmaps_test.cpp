// CPU mipmaps (loader/image/mipmaps.h): sRGB colour averaged in linear light, normal maps
// renormalised, linear data as it is, odd sides by their exact box, and halving k times
// giving level k of the chain.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "image/mipmaps.h"

namespace gp {
namespace {

Image rgb(int w, int h, std::vector<uint8_t> px) { return Image::eightBit(w, h, 3, std::move(px)); }

TEST(Mipmaps, SrgbColourIsAveragedInLinearLight) {
  // Black and white: half the light, sRGB 188 (0.5 linear encodes to 187.5), not 128.
  const Image l1 = halveImage(rgb(2, 1, {0, 0, 0, 255, 255, 255}), MipFilter::SrgbColor);
  ASSERT_EQ(l1.width, 1);
  ASSERT_EQ(l1.height, 1);
  EXPECT_EQ(l1.pixels8, (std::vector<uint8_t>{188, 188, 188}));
  const Image plain = halveImage(rgb(2, 1, {0, 0, 0, 255, 255, 255}), MipFilter::Linear);
  EXPECT_EQ(plain.pixels8, (std::vector<uint8_t>{128, 128, 128}));
}

TEST(Mipmaps, SrgbKeepsEveryUniformValueAndAveragesAlphaAsIs) {
  for (int v = 0; v < 256; ++v) {
    const uint8_t c = uint8_t(v);
    Image img;
    img.width = 2, img.height = 2, img.channels = 4;
    img.pixels8 = {c, c, c, 0, c, c, c, 255, c, c, c, 0, c, c, c, 255};
    const Image l1 = halveImage(img, MipFilter::SrgbColor);
    ASSERT_EQ(l1.pixels8, (std::vector<uint8_t>{c, c, c, 128})) << v;
  }
}

TEST(Mipmaps, NormalMapsAreRenormalised) {
  // +X and +Z average to (0.5, 0, 0.5), renormalised to (0.707, 0, 0.707): 218, 128, 218.
  const Image l1 = halveImage(rgb(2, 1, {255, 128, 128, 128, 128, 255}), MipFilter::NormalMap);
  ASSERT_EQ(l1.pixels8.size(), 3u);
  EXPECT_NEAR(l1.pixels8[0], 218, 1);
  EXPECT_NEAR(l1.pixels8[1], 128, 1);
  EXPECT_NEAR(l1.pixels8[2], 218, 1);
  // Averaged as they are, the two would give a vector of length 0.71 (192, 128, 192).
  const Image plain = halveImage(rgb(2, 1, {255, 128, 128, 128, 128, 255}), MipFilter::Linear);
  EXPECT_EQ(plain.pixels8[0], 192);
  // Any average comes out of unit length (to the 8-bit step).
  const Image mixed = halveImage(rgb(2, 2, {200, 90, 230, 60, 170, 220, 128, 128, 255, 90, 60, 210}), MipFilter::NormalMap);
  double len2 = 0;
  for (int c = 0; c < 3; ++c) len2 += std::pow(mixed.pixels8[size_t(c)] * 2.0 / 255.0 - 1.0, 2);
  EXPECT_NEAR(std::sqrt(len2), 1.0, 0.01);
}

TEST(Mipmaps, OddSidesTakeTheirExactBox) {
  // 3 -> 1: each source texel weighs a third.
  const Image l1 = halveImage(rgb(3, 1, {0, 0, 0, 255, 255, 255, 0, 0, 0}), MipFilter::Linear);
  ASSERT_EQ(l1.width, 1);
  EXPECT_EQ(l1.pixels8[0], 85);
  // 5 -> 2: weights (2, 2, 1) / 5 and (1, 2, 2) / 5.
  const Image l2 = halveImage(rgb(5, 1, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 255, 255, 255}), MipFilter::Linear);
  ASSERT_EQ(l2.width, 2);
  EXPECT_EQ(l2.pixels8[0], 0);
  EXPECT_EQ(l2.pixels8[3], 102);  // 2/5 of 255
}

TEST(Mipmaps, HalvingKTimesIsLevelKOfTheChain) {
  Image img = rgb(37, 20, std::vector<uint8_t>(37 * 20 * 3));
  for (size_t i = 0; i < img.pixels8.size(); ++i) img.pixels8[i] = uint8_t((i * 7919) % 251);
  const std::vector<Image> chain = mipChain(img, MipFilter::SrgbColor);
  ASSERT_EQ(chain.size(), 5u);  // 18x10, 9x5, 4x2, 2x1, 1x1
  EXPECT_EQ(chain.back().width, 1);
  EXPECT_EQ(chain.back().height, 1);
  Image halved = img;
  for (int k = 0; k < 3; ++k) halved = halveImage(halved, MipFilter::SrgbColor);
  EXPECT_EQ(halved.width, chain[2].width);
  EXPECT_EQ(halved.pixels8, chain[2].pixels8);
}

TEST(Mipmaps, FloatImagesAreAveragedAsTheyAre) {
  Image img;
  img.width = 2, img.height = 1, img.channels = 3;
  img.pixelsf = {0.0f, 1.0f, 4.0f, 2.0f, 3.0f, 8.0f};
  const Image l1 = halveImage(img, MipFilter::SrgbColor);
  ASSERT_TRUE(l1.isFloat());
  EXPECT_FLOAT_EQ(l1.pixelsf[0], 1.0f);
  EXPECT_FLOAT_EQ(l1.pixelsf[2], 6.0f);
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// The loop for even sides gives the general loop's bytes, for every channel count and
// filter, on random texels (and odd or 1-texel sides, which both take the general loop).
TEST(Mipmaps, TheEvenSidesLoopGivesTheGeneralLoopsBytes) {
  uint32_t state = 12345u;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  int compared = 0;
  for (int ch = 1; ch <= 4; ++ch)
    for (MipFilter f : {MipFilter::SrgbColor, MipFilter::NormalMap, MipFilter::Linear})
      for (int w : {2, 4, 8, 18, 64, 130, 1, 7})
        for (int h : {2, 8, 66, 1, 5}) {
          Image img;
          img.width = w;
          img.height = h;
          img.channels = ch;
          img.pixels8.resize(size_t(w) * size_t(h) * size_t(ch));
          for (uint8_t& b : img.pixels8) b = uint8_t(next() >> 24);
          const Image fast = detail::halveImage(img, f, true), general = detail::halveImage(img, f, false);
          ASSERT_EQ(fast.pixels8, general.pixels8) << ch << " channels, filter " << int(f) << ", " << w << "x" << h;
          EXPECT_EQ(fast.pixels8, halveImage(img, f).pixels8);
          ++compared;
        }
  EXPECT_EQ(compared, 4 * 3 * 8 * 5);
}

// The four-texels-at-a-time loop (SSE2) and the sRGB loop on the cases random texels rarely
// reach: a normal whose average is zero (+Z), one just past the 1e-6 length, every byte value
// in every channel.
TEST(Mipmaps, TheFourTexelLoopGivesTheGeneralLoopsBytesOnEdgeCases) {
  for (int ch : {1, 2, 3, 4})
    for (MipFilter f : {MipFilter::SrgbColor, MipFilter::NormalMap, MipFilter::Linear}) {
      // 64 x 2: 32 destination texels a row, the source's values a ramp over all 256 bytes
      // (column x, channel c: (x * 4 + c * 67) mod 256 in row 0, its mirror in row 1), then
      // pairs that cancel ((0, 255) and (1, 254) in x, y and z).
      Image img;
      img.width = 64, img.height = 4, img.channels = ch;
      img.pixels8.resize(size_t(64 * 4 * ch));
      for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 64; ++x)
          for (int c = 0; c < ch; ++c) {
            const int v = (x * 4 + c * 67) % 256;
            img.pixels8[size_t((y * 64 + x) * ch + c)] = uint8_t(y == 0 ? v : 255 - v);
          }
      for (int y = 2; y < 4; ++y)
        for (int x = 0; x < 64; ++x)
          for (int c = 0; c < ch; ++c) img.pixels8[size_t((y * 64 + x) * ch + c)] = uint8_t(x % 2 == 0 ? x / 2 % 3 : 255 - x / 2 % 3);
      const Image fast = detail::halveImage(img, f, true), general = detail::halveImage(img, f, false);
      ASSERT_EQ(fast.pixels8, general.pixels8) << ch << " channels, filter " << int(f);
    }
}

// What the renderer uploads: an 8-bit RGB image widened to RGBA with alpha 255, every level
// of its chain holding mipChain's colours of the RGB source (and alpha 255); other images
// (grey, RGBA, float) not copied, their chain mipChain's.
TEST(Mipmaps, UploadLevelsWidenRgbAndKeepTheChainsColours) {
  uint32_t state = 777u;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (MipFilter f : {MipFilter::SrgbColor, MipFilter::NormalMap, MipFilter::Linear})
    for (auto [w, h] : {std::pair{64, 64}, std::pair{130, 66}, std::pair{7, 5}}) {
      Image img = rgb(w, h, std::vector<uint8_t>(size_t(w) * size_t(h) * 3));
      for (uint8_t& b : img.pixels8) b = uint8_t(next() >> 24);
      const UploadLevels up = uploadLevels(img, f, true);
      ASSERT_EQ(up.level0(img).channels, 4);
      const std::vector<Image> chain = mipChain(img, f);
      ASSERT_EQ(up.below.size(), chain.size());
      for (size_t l = 0; l <= chain.size(); ++l) {
        const Image& got = l == 0 ? up.level0(img) : up.below[l - 1];
        const Image& want = l == 0 ? img : chain[l - 1];
        ASSERT_EQ(got.width, want.width);
        ASSERT_EQ(got.height, want.height);
        const size_t n = size_t(want.width) * size_t(want.height);
        for (size_t p = 0; p < n; ++p) {
          for (size_t c = 0; c < 3; ++c)
            ASSERT_EQ(got.pixels8[p * 4 + c], want.pixels8[p * 3 + c])
                << "filter " << int(f) << ", level " << l << ", texel " << p << ", channel " << c;
          ASSERT_EQ(got.pixels8[p * 4 + 3], 255) << "filter " << int(f) << ", level " << l << ", texel " << p;
        }
      }
    }
  for (int ch : {1, 2, 4}) {
    Image img;
    img.width = img.height = 8;
    img.channels = ch;
    img.pixels8.assign(size_t(64 * ch), 100);
    const UploadLevels up = uploadLevels(img, MipFilter::SrgbColor, true);
    EXPECT_EQ(up.widened.width, 0) << ch;
    EXPECT_EQ(&up.level0(img), &img);
    EXPECT_EQ(up.below.size(), mipChain(img, MipFilter::SrgbColor).size());
  }
  Image one = rgb(4, 4, std::vector<uint8_t>(48, 9));
  EXPECT_TRUE(uploadLevels(one, MipFilter::Linear, false).below.empty());
}

// A packed scalar map (viewer/plan/plan.h): its channel becomes the alpha of an RGB or RGBA
// level, texel for texel, and every level's alpha is the level of that channel's own chain
// (plain data, as a one-channel image of it halves), the colours those of the host's chain.
TEST(Mipmaps, AnAlphaChannelFromAnotherImageHalvesAsItsOwnChain) {
  uint32_t state = 4242u;
  auto next = [&] { return uint8_t((state = state * 1664525u + 1013904223u) >> 24); };
  for (MipFilter f : {MipFilter::SrgbColor, MipFilter::NormalMap})
    for (int host_channels : {3, 4})
      for (auto [w, h] : {std::pair{64, 64}, std::pair{130, 66}, std::pair{7, 5}}) {
        const size_t n = size_t(w) * size_t(h);
        Image host = Image::eightBit(w, h, host_channels, std::vector<uint8_t>(n * size_t(host_channels)));
        Image guest = Image::eightBit(w, h, 2, std::vector<uint8_t>(n * 2));  // a kept green and blue run
        for (uint8_t& b : host.pixels8) b = next();
        for (uint8_t& b : guest.pixels8) b = next();
        Image own = Image::eightBit(w, h, 1, std::vector<uint8_t>(n));  // the blue alone
        for (size_t p = 0; p < n; ++p) own.pixels8[p] = guest.pixels8[p * 2 + 1];
        const UploadLevels up = uploadLevels(host, f, true, {&guest, 1});
        const UploadLevels plain = uploadLevels(host, f, true);
        const std::vector<Image> alpha_chain = mipChain(own, MipFilter::Linear);
        ASSERT_EQ(up.below.size(), alpha_chain.size());
        for (size_t l = 0; l <= alpha_chain.size(); ++l) {
          const Image& got = l == 0 ? up.level0(host) : up.below[l - 1];
          const Image& colours = l == 0 ? plain.level0(host) : plain.below[l - 1];
          const Image& alpha = l == 0 ? own : alpha_chain[l - 1];
          ASSERT_EQ(got.channels, 4);
          const size_t m = size_t(got.width) * size_t(got.height);
          ASSERT_EQ(m, size_t(alpha.width) * size_t(alpha.height));
          for (size_t p = 0; p < m; ++p) {
            for (size_t c = 0; c < 3; ++c)
              ASSERT_EQ(got.pixels8[p * 4 + c], colours.pixels8[p * size_t(colours.channels) + c])
                  << "filter " << int(f) << ", " << host_channels << " channels, level " << l << ", texel " << p;
            ASSERT_EQ(got.pixels8[p * 4 + 3], alpha.pixels8[p])
                << "filter " << int(f) << ", " << host_channels << " channels, level " << l << ", texel " << p;
          }
        }
      }
  // An image of another size, a channel it lacks, or a grey host: refused.
  const Image host = rgb(4, 4, std::vector<uint8_t>(48, 9));
  const Image small = Image::eightBit(2, 4, 1, std::vector<uint8_t>(8, 1));
  const Image one = Image::eightBit(4, 4, 1, std::vector<uint8_t>(16, 1));
  EXPECT_THROW(uploadLevels(host, MipFilter::Linear, true, {&small, 0}), std::invalid_argument);
  EXPECT_THROW(uploadLevels(host, MipFilter::Linear, true, {&one, 1}), std::invalid_argument);
  EXPECT_THROW(uploadLevels(one, MipFilter::Linear, true, {&one, 0}), std::invalid_argument);
  Image freed = one;  // its size kept, its texels gone
  freed.pixels8.clear();
  EXPECT_THROW(uploadLevels(host, MipFilter::Linear, true, {&freed, 0}), std::invalid_argument);
}

// The widened level's buffer has room for the whole texture (every level, each rounded up
// to 64 bytes, as llvmpipe lays out a texture's storage), so that, freed after its upload,
// it can hold the next texture's storage on pages already touched.
TEST(Mipmaps, TheWidenedLevelHasRoomForTheWholeTexture) {
  for (auto [w, h] : {std::pair{2048, 2048}, std::pair{130, 66}, std::pair{7, 5}, std::pair{1, 1}})
    for (bool chain : {true, false}) {
      const Image img = rgb(w, h, std::vector<uint8_t>(size_t(w) * size_t(h) * 3, 7));
      const UploadLevels up = uploadLevels(img, MipFilter::Linear, chain);
      size_t storage = (size_t(w) * size_t(h) * 4 + 63) / 64 * 64;
      for (const Image& l : up.below) storage += (size_t(l.width) * size_t(l.height) * 4 + 63) / 64 * 64;
      EXPECT_GE(up.widened.pixels8.capacity(), storage) << w << "x" << h << (chain ? " with" : " without") << " a chain";
      EXPECT_EQ(up.widened.pixels8.size(), size_t(w) * size_t(h) * 4);
      EXPECT_EQ(up.below.empty(), !chain || (w == 1 && h == 1));
    }
}

}  // namespace
}  // namespace gp
