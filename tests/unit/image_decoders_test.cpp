// The light image path's decoders (libpng, libjpeg-turbo) on hostile bytes: every failure
// is one message naming the image and the library's reason, leaves the output untouched
// (the sanitizer run proves the longjmp paths leak nothing), and the pixels limit holds
// before any buffer is allocated. The fuzz seeds (fuzz/seeds/image/) decode as
// OpenImageIO decodes them; the writer writes exactly the path it is given, and valid PNGs.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "image/image.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace gp {
namespace {

std::vector<uint8_t> bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const fs::path kSeeds = fs::path(GP_SOURCE_DIR) / "fuzz" / "seeds" / "image";

// A decode that failed must leave the image as it was given: here, with a marker.
void expectFailsCleanly(const std::vector<uint8_t>& bytes, const std::string& why, const char* reason_part) {
  Image img;
  img.width = 7;
  std::string err;
  EXPECT_FALSE(decodeImage(bytes, "images[1]", &img, &err)) << why;
  EXPECT_EQ(err.rfind("images[1]: ", 0), 0u) << why << ": " << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  if (reason_part) {
    EXPECT_NE(err.find(reason_part), std::string::npos) << why << ": " << err;
  }
  EXPECT_EQ(img.width, 7) << why;
  EXPECT_TRUE(img.pixels8.empty() && img.pixelsf.empty()) << why;
}

// The probe's idct_scaled says how a reduced decode rounds odd sides: a JPEG's (in the IDCT)
// up, any other's (decoded, then halved) down. The plan packs two images into one texture
// only where they reduce alike (viewer/plan/plan.h).
TEST(ImageDecoders, TheProbeSaysHowAReducedDecodeRoundsItsSides) {
  int odd = 0;
  for (const auto& e : fs::directory_iterator(kSeeds)) {
    const std::string ext = e.path().extension().string();
    if ((ext != ".png" && ext != ".jpg") || e.path().filename() == "truncated.jpg") continue;
    const auto bytes = bytesOf(e.path());
    ImageProbe probe;
    Image half;
    std::string err;
    ASSERT_TRUE(probeImage(bytes, e.path().filename().string(), &probe, &err)) << err;
    ASSERT_TRUE(decodeImageReduced(bytes, e.path().filename().string(), 1, MipFilter::Linear, &half, &err)) << err;
    EXPECT_EQ(probe.idct_scaled, ext == ".jpg") << e.path();
    EXPECT_EQ(half.width, probe.idct_scaled ? (probe.width + 1) / 2 : std::max(1, probe.width / 2)) << e.path();
    EXPECT_EQ(half.height, probe.idct_scaled ? (probe.height + 1) / 2 : std::max(1, probe.height / 2)) << e.path();
    odd += probe.width % 2 || probe.height % 2;
  }
  EXPECT_GT(odd, 0) << "no seed of an odd side: the rounding is not checked";
}

TEST(ImageDecoders, SeedsDecodeAsOpenImageIoDecodesThem) {
  int png = 0, jpeg = 0;
  for (const auto& e : fs::directory_iterator(kSeeds)) {
    const std::string ext = e.path().extension().string();
    if ((ext != ".png" && ext != ".jpg") || e.path().filename() == "truncated.jpg") continue;
    const auto bytes = bytesOf(e.path());
    Image light, oiio;
    ImageProbe probe;
    std::string err;
    ASSERT_TRUE(probeImage(bytes, e.path().filename().string(), &probe, &err)) << err;
    ASSERT_TRUE(decodeImage(bytes, e.path().filename().string(), &light, &err)) << err;
    ASSERT_TRUE(decodeImageWithOiio(bytes, e.path().filename().string(), &oiio, &err)) << err;
    // The probe says what the decode returns (the limits are checked on it).
    EXPECT_EQ(probe.width, light.width) << e.path();
    EXPECT_EQ(probe.height, light.height) << e.path();
    EXPECT_EQ(probe.channels, light.channels) << e.path();
    ASSERT_EQ(light.width, oiio.width) << e.path();
    ASSERT_EQ(light.height, oiio.height) << e.path();
    ASSERT_EQ(light.channels, oiio.channels) << e.path();
    ASSERT_EQ(light.pixels8.size(), size_t(light.width) * light.height * light.channels);
    int worst = 0;
    for (size_t i = 0; i < light.pixels8.size(); ++i)
      worst = std::max(worst, std::abs(int(light.pixels8[i]) - int(oiio.pixels8[i])));
    // 16-bit PNGs: OpenImageIO rounds to 8 bits, libpng (as stb did) keeps the high byte.
    const bool sixteen = e.path().filename().string().find("16") != std::string::npos;
    EXPECT_LE(worst, sixteen ? 1 : 0) << e.path();
    (ext == ".png" ? png : jpeg)++;
  }
  EXPECT_GE(png, 20);
  EXPECT_GE(jpeg, 6);
}

TEST(ImageDecoders, PaletteTransparencyAndGreyDepthsExpandAsStbDid) {
  Image img;
  std::string err;
  ASSERT_TRUE(decodeImage(bytesOf(kSeeds / "palette8_trns.png"), "p", &img, &err)) << err;
  EXPECT_EQ(img.channels, 4);  // palette + tRNS: RGBA
  ASSERT_TRUE(decodeImage(bytesOf(kSeeds / "grey1.png"), "g", &img, &err)) << err;
  EXPECT_EQ(img.channels, 1);
  for (uint8_t v : img.pixels8) EXPECT_TRUE(v == 0 || v == 255) << int(v);  // 1 bit scaled to 8
  ASSERT_TRUE(decodeImage(bytesOf(kSeeds / "rgb8_trns.png"), "t", &img, &err)) << err;
  EXPECT_EQ(img.channels, 4);
  // The tRNS colour (0, 5, 13) occurs in no pixel of the seed: every alpha is opaque.
  for (size_t i = 3; i < img.pixels8.size(); i += 4) EXPECT_EQ(img.pixels8[i], 255);
}

TEST(ImageDecoders, EveryTruncationOfAPngOrJpegFailsCleanly) {
  for (const char* name : {"rgba8.png", "rgba8_adam7.png", "palette4.png", "baseline420.jpg", "progressive420.jpg"}) {
    const auto whole = bytesOf(kSeeds / name);
    ASSERT_GT(whole.size(), 40u) << name;
    // From inside the signature to one byte short of the end (a JPEG's EOI is two bytes).
    for (size_t cut = 4; cut + 2 < whole.size(); cut += std::max<size_t>(1, whole.size() / 60)) {
      const std::vector<uint8_t> part(whole.begin(), whole.begin() + long(cut));
      Image img;
      std::string err;
      if (decodeImage(part, "images[1]", &img, &err)) {
        ADD_FAILURE() << name << " cut at " << cut << " of " << whole.size() << " decoded";
        continue;
      }
      expectFailsCleanly(part, std::string(name) + " cut at " + std::to_string(cut), nullptr);
    }
  }
}

TEST(ImageDecoders, CorruptDataIsTheLibrarysReason) {
  // A PNG whose IDAT CRC is wrong (its data intact): libpng refuses the chunk.
  auto png = bytesOf(kSeeds / "rgb8.png");
  const char* tag = "IDAT";
  const size_t idat = size_t(std::search(png.begin(), png.end(), tag, tag + 4) - png.begin());
  const size_t length = size_t(png[idat - 4]) << 24 | size_t(png[idat - 3]) << 16 | size_t(png[idat - 2]) << 8 | png[idat - 1];
  png[idat + 4 + length] ^= 0x55;
  expectFailsCleanly(png, "IDAT CRC", "CRC error");
  // Its zlib stream broken instead: zlib's reason, through libpng.
  png = bytesOf(kSeeds / "rgb8.png");
  png[idat + 6] ^= 0x55;
  expectFailsCleanly(png, "IDAT data", "IDAT");
  // A JPEG whose Huffman table claims more codes than it holds (stb_image's
  // stbi__build_huffman read past its table on such a file; libjpeg refuses it).
  auto jpg = bytesOf(kSeeds / "baseline444.jpg");
  const uint8_t dht[] = {0xff, 0xc4};
  const auto at = std::search(jpg.begin(), jpg.end(), dht, dht + 2) - jpg.begin();
  ASSERT_LT(size_t(at), jpg.size());
  for (int i = 0; i < 16; ++i) jpg[size_t(at) + 5 + size_t(i)] = 0xff;  // BITS[1..16]
  expectFailsCleanly(jpg, "bad Huffman table", "Huffman");
}

void putBig32(std::vector<uint8_t>* out, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) (*out)[at + size_t(k)] = uint8_t(v >> (24 - 8 * k));
}

uint32_t pngCrc(const uint8_t* p, size_t n) {
  uint32_t crc = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

// The zlib stream's Adler-32 (its last four bytes) is not checked: the IDAT chunk's CRC-32,
// which libpng checks (above), covers those compressed bytes already. A wrong sum under a
// right CRC decodes to the same pixels; a wrong CRC is still refused.
TEST(ImageDecoders, AWrongAdler32UnderARightCrcDecodesTheSamePixels) {
  const auto good = bytesOf(kSeeds / "rgb8.png");
  auto png = good;
  const char* tag = "IDAT";
  const size_t idat = size_t(std::search(png.begin(), png.end(), tag, tag + 4) - png.begin());
  const size_t length = size_t(png[idat - 4]) << 24 | size_t(png[idat - 3]) << 16 | size_t(png[idat - 2]) << 8 | png[idat - 1];
  png[idat + 4 + length - 1] ^= 0x55;  // the Adler-32's low byte
  putBig32(&png, idat + 4 + length, pngCrc(png.data() + idat, 4 + length));
  Image want, got;
  std::string err;
  ASSERT_TRUE(decodeImage(good, "images[0]", &want, &err)) << err;
  ASSERT_TRUE(decodeImage(png, "images[0]", &got, &err)) << err;
  EXPECT_EQ(got.width, want.width);
  EXPECT_EQ(got.channels, want.channels);
  EXPECT_EQ(got.pixels8, want.pixels8);
  png[idat + 4 + length] ^= 0x01;  // and now the CRC is wrong too
  expectFailsCleanly(png, "IDAT CRC over a wrong Adler-32", "CRC error");
}

// The channels a caller keeps (decodeImageReduced's `keep`): a PNG drops the others row by
// row as it decodes, an interlaced PNG and a JPEG after the decode; each gives the kept
// channels of the whole decode, Image::first_channel where they start, and halving keeps it.
TEST(ImageDecoders, KeptChannelsAreTheWholeDecodesOnEveryPath) {
  for (const char* seed : {"rgb8.png", "rgba8.png", "rgba8_adam7.png", "rgb16.png", "palette8.png", "grey8.png",
                           "baseline444.jpg"}) {
    const auto bytes = bytesOf(kSeeds / seed);
    Image whole;
    std::string err;
    ASSERT_TRUE(decodeImage(bytes, "images[0]", &whole, &err)) << seed << ": " << err;
    for (const ChannelRun run : {ChannelRun{0, 1}, ChannelRun{1, 2}, ChannelRun{2, 1}, ChannelRun{0, 4}}) {
      const ChannelRun kept = keptChannels(whole.channels, run);
      const std::string what = std::string(seed) + " keep " + std::to_string(run.first) + "+" + std::to_string(run.count);
      Image want = whole;
      want.channels = kept.count;
      want.first_channel = kept.first;
      want.pixels8.clear();
      for (size_t p = 0; p < size_t(whole.width) * size_t(whole.height); ++p)
        for (int c = 0; c < kept.count; ++c)
          want.pixels8.push_back(whole.pixels8[p * size_t(whole.channels) + size_t(kept.first + c)]);
      Image got;
      ASSERT_TRUE(decodeImageReduced(bytes, "images[0]", 0, MipFilter::Linear, &got, &err, kDefaultMaxImagePixels, run))
          << what << ": " << err;
      EXPECT_EQ(got.channels, want.channels) << what;
      EXPECT_EQ(got.first_channel, want.first_channel) << what;
      EXPECT_EQ(got.pixels8, want.pixels8) << what;
      if (std::string(seed).find(".jpg") != std::string::npos) continue;  // reduced by the IDCT instead
      Image half;
      ASSERT_TRUE(decodeImageReduced(bytes, "images[0]", 1, MipFilter::Linear, &half, &err, kDefaultMaxImagePixels, run))
          << what << ": " << err;
      const Image want_half = halveImage(want, MipFilter::Linear);
      EXPECT_EQ(half.channels, want.channels) << what;
      EXPECT_EQ(half.first_channel, want.first_channel) << what;
      EXPECT_EQ(half.pixels8, want_half.pixels8) << what;
    }
  }
}

// Found by fuzz_image: a run-length HDR whose second scanline breaks off. OpenImageIO
// fails on it after the first; the decode must still leave the image as it was.
TEST(ImageDecoders, HdrThatBreaksHalfWayLeavesNoImage) {
  const auto bytes = bytesOf(fs::path(GP_SOURCE_DIR) / "tests/data/hostile/fuzz_hdr_short_scanline.hdr");
  ImageProbe probe;
  std::string err;
  ASSERT_TRUE(probeImage(bytes, "images[1]", &probe, &err)) << err;
  EXPECT_TRUE(probe.is_float);
  expectFailsCleanly(bytes, "short HDR scanline", "cannot decode the hdr image");
}

// The seed with IHDR's width and height replaced (and its CRC made right, or libpng stops
// earlier for another reason).
std::vector<uint8_t> withSize(const char* seed, uint32_t width, uint32_t height) {
  auto png = bytesOf(kSeeds / seed);
  putBig32(&png, 16, width);
  putBig32(&png, 20, height);
  putBig32(&png, 29, pngCrc(png.data() + 12, 17));
  return png;
}

// A chunk of the given type and data inserted after IHDR, with a right CRC.
std::vector<uint8_t> withChunkAfterIhdr(std::vector<uint8_t> png, const char* type, const std::string& data) {
  std::vector<uint8_t> chunk(12 + data.size());
  putBig32(&chunk, 0, uint32_t(data.size()));
  std::memcpy(chunk.data() + 4, type, 4);
  std::memcpy(chunk.data() + 8, data.data(), data.size());
  putBig32(&chunk, 8 + data.size(), pngCrc(chunk.data() + 4, 4 + data.size()));
  png.insert(png.begin() + 33, chunk.begin(), chunk.end());
  return png;
}

TEST(ImageDecoders, PixelsLimitHoldsBeforeAnyAllocation) {
  // A PNG header claiming 60000 x 60000 RGBA (14 GB decoded) with no data behind it: the
  // decode names the limit; were the buffer allocated first, it would fail for memory.
  auto png = withSize("rgba8.png", 60000, 60000);
  ImageProbe probe;
  std::string err;
  ASSERT_TRUE(probeImage(png, "images[1]", &probe, &err)) << err;
  EXPECT_EQ(probe.width, 60000);
  expectFailsCleanly(png, "60000 x 60000", "over the pixels limit");
  // And a JPEG over a caller's own limit.
  Image img;
  EXPECT_FALSE(decodeImage(bytesOf(kSeeds / "baseline444.jpg"), "images[2]", &img, &err, 100));
  EXPECT_NE(err.find("16x16 pixels, over the pixels limit of 100"), std::string::npos) << err;
  EXPECT_TRUE(img.pixels8.empty());
}

// A field of /proc/self/status in KiB (VmSize: the address space now; VmPeak: its most).
uint64_t procStatusKib(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field, 0) == 0) return std::stoull(line.substr(std::strlen(field) + 1));
  ADD_FAILURE() << "no " << field << " in /proc/self/status";
  return 0;
}

TEST(ImageDecoders, ARowTooWideForMemoryFailsOnTheLimitBeforeLibpngSizesItsRows) {
  // One row of 2^31 - 1 RGBA pixels: libpng's row buffers alone would be 8 GB; the pixels
  // limit is checked on IHDR's size before libpng starts its rows.
  const auto png = withSize("rgba8.png", 0x7fffffffu, 1);
  const uint64_t before = procStatusKib("VmSize:");
  ImageProbe probe;
  std::string err;
  ASSERT_TRUE(probeImage(png, "images[1]", &probe, &err)) << err;
  EXPECT_EQ(probe.width, 0x7fffffff);
  EXPECT_EQ(probe.channels, 4);
  expectFailsCleanly(png, "2147483647 x 1", "2147483647x1 pixels, over the pixels limit");
  EXPECT_LT(procStatusKib("VmPeak:"), before + (256u << 10)) << "KiB; libpng sized its rows";
}

TEST(ImageDecoders, AChunkThatClaimsGigabytesIsSkippedNotAllocated) {
  // A fuzz finding: 200 bytes whose zTXt chunk claims 2 GB (libpng 1.6 allocated the claim
  // before reading it). Only IHDR, PLTE, tRNS, IDAT and IEND are read now; the rest is
  // skipped through a fixed buffer, so the file fails where its bytes end, and the address
  // space never grows by the claim (each test runs in a process of its own under ctest,
  // so the peak before is about the size now).
  const auto bytes = bytesOf(fs::path(GP_SOURCE_DIR) / "tests/data/hostile/png_ztxt_claims_2gb.png");
  const uint64_t before = procStatusKib("VmSize:");
  expectFailsCleanly(bytes, "zTXt of 2 GB", "the data ends early");
  EXPECT_LT(procStatusKib("VmPeak:"), before + (256u << 10)) << "KiB; the claim was allocated";
  // The same for a chunk no reader knows, an iCCP profile and a text chunk, each claiming
  // 1 GB after the IHDR of a good image.
  for (const char* type : {"zTXt", "iCCP", "tEXt", "iTXt", "eXIf", "sPLT", "prVt"}) {
    auto png = withChunkAfterIhdr(bytesOf(kSeeds / "rgb8.png"), type, "x");
    putBig32(&png, 33, 1u << 30);
    expectFailsCleanly(png, type, "the data ends early");
  }
}

// Found by fuzz_image: a 54-byte Radiance HDR claiming one row of 844 244 pixels (within the
// pixels limit: a 10 MB image). OpenImageIO's read_image converted it through a buffer of 256
// such rows, 2.6 GB; one claiming 67 million pixels asked for 206 GB and ended the process
// with an uncaught std::bad_alloc. Now the rows are read one by one, and the address space
// grows by the image and one row, not by the claim times 256.
TEST(ImageDecoders, AWideHdrRowIsReadWithoutAHugeBuffer) {
  const auto bytes = bytesOf(fs::path(GP_SOURCE_DIR) / "tests/data/hostile/fuzz_hdr_wide_row.hdr");
  ImageProbe probe;
  std::string err;
  ASSERT_TRUE(probeImage(bytes, "images[0]", &probe, &err)) << err;  // also opens the module first
  ASSERT_EQ(probe.width, 844244);
  ASSERT_EQ(probe.height, 1);
  const uint64_t before = procStatusKib("VmSize:");
  expectFailsCleanly(bytes, "a row of 844 244 pixels", "Read error reading pixels on scanline 0");
  EXPECT_LT(procStatusKib("VmPeak:"), before + (256u << 10)) << "KiB; OpenImageIO sized 256 rows";
}

// Found by fuzz_image with EXR seeds: a 281-byte OpenEXR file one of whose header attributes
// claims 1.6 GB; OpenEXR allocated the claim inside the header probe before reading it. The
// header's claims are now checked against the file's length before OpenImageIO sees the bytes
// (the module is not even opened for it), and a well-formed EXR still decodes.
TEST(ImageDecoders, AnExrAttributeThatClaimsGigabytesIsRefusedFirst) {
  const auto bytes = bytesOf(fs::path(GP_SOURCE_DIR) / "tests/data/hostile/fuzz_exr_attribute_claims_2gb.exr");
  const uint64_t before = procStatusKib("VmSize:");
  ImageProbe probe;
  std::string err;
  EXPECT_FALSE(probeImage(bytes, "images[1]", &probe, &err));
  EXPECT_EQ(err, "images[1]: cannot read the header of the exr image (header attribute 'da??Window' claims "
                 "1634692198 bytes, past the end of the file)");
  expectFailsCleanly(bytes, "EXR attribute of 1.6 GB", "claims 1634692198 bytes, past the end of the file");
  EXPECT_LT(procStatusKib("VmPeak:"), before + (256u << 10)) << "KiB; the claim was allocated";

  const fs::path d = test::scratchDir("image-decoders", "exr");
  std::vector<uint8_t> px(8 * 4 * 3);
  for (size_t i = 0; i < px.size(); ++i) px[i] = uint8_t(i * 7);
  ASSERT_TRUE(writeImage((d / "ok.exr").string(), 8, 4, 3, px.data(), &err)) << err;
  Image img;
  ASSERT_TRUE(decodeImage(bytesOf(d / "ok.exr"), "images[0]", &img, &err)) << err;
  EXPECT_EQ(img.width, 8);
  EXPECT_EQ(img.height, 4);
  EXPECT_TRUE(img.isFloat());
}

// Found by fuzz_image with EXR seeds: a 337-byte OpenEXR file whose offset table points past
// its end. OpenImageIO 2.4's in-memory reader clamped that read in unsigned arithmetic and
// copied from beyond the buffer (ASan: heap-buffer-overflow in IOMemReader::pread); OpenEXR
// then complained of whatever bytes it found there. The module's own reader stops at the last
// byte, so OpenEXR sees the file end where it ends (the sanitized suite also catches a read
// past the buffer here).
TEST(ImageDecoders, AnExrOffsetPastTheEndReadsNothingBeyondTheFile) {
  const auto bytes = bytesOf(fs::path(GP_SOURCE_DIR) / "tests/data/hostile/fuzz_exr_offset_past_end.exr");
  expectFailsCleanly(bytes, "EXR offset past the end", "Unexpected end of file.");
}

// Four OpenEXR files written by hand after the file layout (3 half channels):
// - exr_multipart_part_claims_5gb.exr: a multi-part file whose one scanline part claims
//   16 777 210 x 4 pixels with ZIP's 16-line chunks; 5.2 GB of address space in the probe;
// - exr_scanline_claims_6gb.exr, 341 bytes: an uncompressed scanline image of 268 435 456 x 1
//   pixels. OpenEXR and OpenImageIO allocated its line buffers inside the header probe: the
//   process's address space grew by 6.2 GB before the pixels limit could refuse the image;
// - exr_tiles_claim_2gb.exr: 8 x 4 pixels in tiles of 134 217 732 x 4 texels (what a fuzz
//   finding claimed, docs/fuzzing.md); OpenEXR 3.1 refuses this one itself, with no message;
// - exr_channel_list_swallows_attributes.exr: a channel list of 55 bytes that claims 200, so
//   that the header walk skipped the attributes OpenEXR went on to read (the way the tile
//   finding's claim got past the walk).
// And one fuzz_image found with the walk that followed sizes, tiles and channel bytes:
// - fuzz_exr_default_zip_claims_25gb.exr, 181 bytes: 16 777 210 x 4 pixels with no
//   compression attribute, so OpenEXR's default, ZIP, 16 scanlines a chunk. The probe's
//   address space grew by 25 GB (13 GB with OpenEXR on one thread).
// - fuzz_exr_one_line_full_zip_chunk.exr, 573 bytes, found with the walk above: one line of
//   1 572 638 pixels (the last of its repeated dataWindow attributes, as in OpenEXR), ZIP by
//   default. OpenEXR sizes its line buffers for 16 lines however few the image has: 1.4 GB.
// And three that a review of the walk wrote (the probe's growth before, in address space):
// - exr_deep_tiles_claim_6gb.exr: a single-part deep tiled file (version bit 11, no bit 9,
//   as OpenEXR writes one) whose tiles are 23 170 x 23 170: +6.1 GB, since the walk took the
//   part for a scanline one; the type attribute says now;
// - exr_repeated_channels_hide_bytes.exr: 20 FLOAT channels, then a second channels
//   attribute of one HALF, which OpenEXR adds to the first: +1.25 GB;
// - exr_float_vector_desyncs_the_walk.exr: a floatvector of 5 bytes, of which OpenEXR reads 4
//   and takes the fifth as the next attribute's name (a 268 435 456-pixel dataWindow): +1.5 GB.
// - fuzz_exr_deep_tiles_default_window.exr, found after that review: the deep tiles with no
//   dataWindow attribute, so OpenEXR's default 64 x 64 window; 2 GB in one allocation.
// - fuzz_exr_unknown_pixel_type.exr, from the fixed CI run of the harness: a channel of
//   pixel type 8194, which OpenEXR reads and OpenImageIO aborts on (an assertion).
// - exr_string_vector_runs_past.exr (hand-written): a 13-byte string vector whose second
//   string claims 9 bytes, where OpenEXR would read past the value into the next attribute.
// The walk now refuses each, by name, before the module sees the bytes.
TEST(ImageDecoders, AnExrThatClaimsHugeChunksIsRefusedBeforeTheModuleAllocates) {
  const fs::path hostile = fs::path(GP_SOURCE_DIR) / "tests/data/hostile";
  const uint64_t before = procStatusKib("VmSize:");
  const std::pair<const char*, const char*> kCases[] = {
      {"exr_scanline_claims_6gb.exr",
       "header attribute 'dataWindow' asks for chunks of 268435456 texels of 6 bytes, more than the 64 MiB a chunk of a 341-byte file may have"},
      {"exr_tiles_claim_2gb.exr",
       "header attribute 'tiles' asks for chunks of 536870928 texels of 6 bytes, more than the 64 MiB a chunk of a 561-byte file may have"},
      {"fuzz_exr_default_zip_claims_25gb.exr",
       "header attribute 'dataWindow' asks for chunks of 268435360 texels of 8 bytes, more than the 64 MiB a chunk of a 181-byte file may have"},
      {"fuzz_exr_one_line_full_zip_chunk.exr",
       "header attribute 'dataWindow' asks for chunks of 25162208 texels of 6 bytes, more than the 64 MiB a chunk of a 573-byte file may have"},
      {"exr_multipart_part_claims_5gb.exr",
       "header attribute 'dataWindow' asks for chunks of 268435360 texels of 6 bytes, more than the 64 MiB a chunk of a 385-byte file may have"},
      {"exr_deep_tiles_claim_6gb.exr",
       "header attribute 'tiles' asks for chunks of 536848900 texels of 8 bytes, more than the 64 MiB a chunk of a "
       "1099-byte file may have"},
      {"exr_repeated_channels_hide_bytes.exr",
       "header attribute 'dataWindow' asks for chunks of 16777216 texels of 82 bytes, more than the 64 MiB a chunk of "
       "a 730-byte file may have"},
      {"exr_float_vector_desyncs_the_walk.exr", "header attribute 'fv' of type floatvector holds 4 bytes, not the 5 it claims"},
      {"fuzz_exr_deep_tiles_default_window.exr",
       "header attribute 'tiles' asks for chunks of 536848900 texels of 8 bytes, more than the 64 MiB a chunk of a "
       "1099-byte file may have"},
      {"fuzz_exr_unknown_pixel_type.exr", "header attribute 'channels' has a channel of pixel type 8194"},
      {"exr_string_vector_runs_past.exr", "header attribute 'views' has a string vector that runs past its 13 bytes"},
      {"exr_channel_list_swallows_attributes.exr",
       "header attribute 'channels' of type chlist holds 55 bytes, not the 200 it claims"}};
  for (const auto& [file, reason] : kCases) {
    const auto bytes = bytesOf(hostile / file);
    ImageProbe probe;
    std::string err;
    EXPECT_FALSE(probeImage(bytes, "images[1]", &probe, &err)) << file;
    EXPECT_EQ(err, std::string("images[1]: cannot read the header of the exr image (") + reason + ")") << file;
    expectFailsCleanly(bytes, file, reason);
  }
  EXPECT_LT(procStatusKib("VmPeak:"), before + (256u << 10)) << "KiB; a claimed chunk was allocated";
}

// The same walk passes every well-formed layout: the seeds (scanline uncompressed and ZIPS,
// tiled), what OpenImageIO writes, and a deep tiled file of 16 x 4096 pixels in 16 x 16
// tiles (OpenImageIO's; its 256 tiles were once counted as 4096 scanline blocks).
TEST(ImageDecoders, WellFormedExrHeadersPassTheWalk) {
  {
    ImageProbe probe;
    std::string err;
    EXPECT_TRUE(probeImage(bytesOf(fs::path(GP_SOURCE_DIR) / "tests/data/exr/deep_tile_16x4096.exr"), "deep", &probe,
                           &err))
        << err;
    EXPECT_EQ(probe.width, 16);
    EXPECT_EQ(probe.height, 4096);
  }
  for (const char* seed : {"scanline_none.exr", "scanline_zips.exr", "tiled_none.exr"}) {
    Image img;
    std::string err;
    EXPECT_TRUE(decodeImage(bytesOf(kSeeds / seed), seed, &img, &err)) << err;
    EXPECT_EQ(img.width, 8) << seed;
  }
}

TEST(ImageDecoders, AncillaryChunksThePixelsDoNotNeedChangeNothing) {
  // A text chunk, a compressed text chunk, an sRGB and a gAMA chunk, all well formed:
  // the pixels are the seed's.
  Image plain, extra;
  std::string err;
  const auto seed = bytesOf(kSeeds / "rgb8.png");
  ASSERT_TRUE(decodeImage(seed, "a", &plain, &err)) << err;
  auto png = withChunkAfterIhdr(seed, "tEXt", std::string("Comment\0made by a test", 23));
  png = withChunkAfterIhdr(png, "zTXt", std::string("Comment\0\0\x78\x9c\x03\x00\x00\x00\x00\x01", 17));
  png = withChunkAfterIhdr(png, "sRGB", std::string("\0", 1));
  png = withChunkAfterIhdr(png, "gAMA", std::string("\0\0\xb1\x8f", 4));
  ASSERT_TRUE(decodeImage(png, "b", &extra, &err)) << err;
  EXPECT_EQ(extra.width, plain.width);
  EXPECT_EQ(extra.channels, plain.channels);
  EXPECT_EQ(extra.pixels8, plain.pixels8);
}

TEST(ImageDecoders, WritesExactlyThePathGivenAndReportsAFullDisk) {
  const fs::path dir = test::scratchDir("image-decoders", "write");
  const uint8_t px[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 9, 9, 9};
  std::string err;
  ASSERT_TRUE(writeImage((dir / "noext").string(), 2, 2, 3, px, &err)) << err;
  EXPECT_TRUE(fs::exists(dir / "noext"));
  EXPECT_FALSE(fs::exists(dir / "noext.png"));
  Image back;
  ASSERT_TRUE(readImageFile((dir / "noext").string(), &back, &err)) << err;
  ASSERT_EQ(back.pixels8.size(), 12u);
  EXPECT_EQ(std::memcmp(back.pixels8.data(), px, 12), 0);
  EXPECT_FALSE(writeImage("/dev/full", 2, 2, 3, px, &err));
  EXPECT_NE(err.find("/dev/full: cannot write the image (No space left on device)"), std::string::npos) << err;
  EXPECT_FALSE(writeImage((dir / "no-such-folder" / "a.png").string(), 2, 2, 3, px, &err));
  EXPECT_NE(err.find("No such file or directory"), std::string::npos) << err;
}

uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }

// The writer's own path (Paeth rows, libdeflate, IDAT chunks written through libpng): every
// channel count and an odd size come back through libpng as written; the file is a PNG whose
// chunks each carry a right CRC, IDAT chunks of at most 1 MiB, and rows that all say Paeth.
TEST(ImageDecoders, WrittenPngsAreValidAndComeBackAsWritten) {
  const fs::path dir = test::scratchDir("image-decoders", "png-write");
  uint32_t seed = 12345;
  for (int channels = 1; channels <= 4; ++channels)
    for (const auto& [w, h, noise] : {std::tuple{1, 1, false}, std::tuple{7, 5, true}, std::tuple{613, 457, false},
                                      std::tuple{1100, 1000, true}}) {
      if (noise && w > 1000 && channels != 4) continue;  // one large incompressible image is enough
      std::vector<uint8_t> px(size_t(w) * size_t(h) * size_t(channels));
      for (size_t i = 0; i < px.size(); ++i) {
        seed = seed * 1664525u + 1013904223u;
        const size_t x = i / size_t(channels) % size_t(w), y = i / size_t(channels) / size_t(w);
        px[i] = noise ? uint8_t(seed >> 24) : uint8_t(x * 3 + y * 5 + i % size_t(channels) * 40);
      }
      const std::string what = std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(channels);
      const fs::path path = dir / (what + ".png");
      std::string err;
      ASSERT_TRUE(writeImage(path.string(), w, h, channels, px.data(), &err)) << err;
      Image back;
      ASSERT_TRUE(readImageFile(path.string(), &back, &err)) << what << ": " << err;
      EXPECT_EQ(back.width, w);
      EXPECT_EQ(back.height, h);
      EXPECT_EQ(back.channels, channels);
      EXPECT_TRUE(back.pixels8 == px) << what;
      const std::vector<uint8_t> file = bytesOf(path);
      static const uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
      ASSERT_GE(file.size(), 8u);
      ASSERT_EQ(std::memcmp(file.data(), kSignature, 8), 0) << what;
      std::vector<std::string> names;
      std::vector<uint8_t> zdata;
      for (size_t at = 8; at + 12 <= file.size();) {
        const uint32_t n = be32(&file[at]);
        ASSERT_LE(at + 12 + n, file.size()) << what;
        const std::string name(reinterpret_cast<const char*>(&file[at + 4]), 4);
        names.push_back(name);
        EXPECT_EQ(be32(&file[at + 8 + n]), uint32_t(crc32(0, &file[at + 4], uInt(n + 4)))) << what << " " << name;
        if (name == "IDAT") {
          EXPECT_LE(n, 1u << 20) << what;
          zdata.insert(zdata.end(), &file[at + 8], &file[at + 8 + n]);
        }
        at += 12 + n;
      }
      ASSERT_GE(names.size(), 3u) << what;
      EXPECT_EQ(names.front(), "IHDR") << what;
      EXPECT_EQ(names.back(), "IEND") << what;
      if (w == 1100) {
        EXPECT_GT(names.size(), 4u) << what << ": the image takes more than one IDAT chunk";
      }
      const size_t row = size_t(w) * size_t(channels);
      std::vector<uint8_t> raw((row + 1) * size_t(h));
      uLongf raw_size = uLongf(raw.size());
      ASSERT_EQ(uncompress(raw.data(), &raw_size, zdata.data(), uLong(zdata.size())), Z_OK) << what;
      ASSERT_EQ(raw_size, raw.size()) << what;
      for (int y = 0; y < h; ++y) ASSERT_EQ(raw[size_t(y) * (row + 1)], 4) << what << ": row " << y << " is not Paeth";
    }
}

}  // namespace
}  // namespace gp
