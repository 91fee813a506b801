// The two image paths (libpng / libjpeg-turbo for PNG/JPEG, OpenImageIO for the rest) decode the same files to
// the same pixels (JPEG within 3 levels: decoders differ that much), and a headless PNG/JPEG
// render loads neither OpenImageIO, nor GLFW, nor X11.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "image/image.h"
#include "run_cli.h"

namespace fs = std::filesystem;

namespace gp {
namespace {

std::vector<uint8_t> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int maxDifference(const Image& a, const Image& b) {
  int worst = 0;
  for (size_t i = 0; i < a.pixels8.size(); ++i) worst = std::max(worst, std::abs(int(a.pixels8[i]) - int(b.pixels8[i])));
  return worst;
}

TEST(ImagePaths, PngAndJpegDecodeAlikeOnBothPaths) {
  int files = 0;
  for (const char* dir : {"samples/worksheet", "samples/nissibeach", "tests/data/orientation"})
    for (const auto& e : fs::directory_iterator(fs::path(GP_SOURCE_DIR) / dir)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".png" && ext != ".jpg") continue;
      const auto bytes = readBytes(e.path());
      Image light, oiio;
      std::string err;
      ASSERT_TRUE(decodeImage(bytes, e.path().string(), &light, &err)) << err;
      ASSERT_TRUE(decodeImageWithOiio(bytes, e.path().string(), &oiio, &err)) << err;
      ASSERT_EQ(light.width, oiio.width);
      ASSERT_EQ(light.height, oiio.height);
      ASSERT_EQ(light.channels, oiio.channels);
      ASSERT_EQ(light.pixels8.size(), oiio.pixels8.size());
      EXPECT_LE(maxDifference(light, oiio), ext == ".png" ? 0 : 3) << e.path();
      ++files;
    }
  EXPECT_GE(files, 20);
}

// Each shared library the process loads, from the dynamic loader's own trace.
std::string loadedLibraries(const std::string& args) {
  return test::runCli(args, "LD_DEBUG=files", "2>&1 >/dev/null").output;
}

TEST(ImagePaths, HeadlessRenderLoadsNoOpenImageIoNoGlfwNoX11) {
  const fs::path out = fs::path(GP_BINARY_DIR) / "image-paths-test.png";
  const std::string libs = loadedLibraries("render " + std::string(GP_SOURCE_DIR) +
                                           "/samples/nissibeach/nissibeach.gltf --size 64 -o " + out.string());
  ASSERT_NE(libs.find("libOSMesa"), std::string::npos) << "the trace shows no library at all";
  EXPECT_EQ(libs.find("libOpenImageIO"), std::string::npos);
  EXPECT_EQ(libs.find("libglfw"), std::string::npos);
  EXPECT_EQ(libs.find("libX11"), std::string::npos);
  EXPECT_TRUE(fs::exists(out));
  // --reference compares with OpenImageIO: the module is loaded then, which shows the check
  // can see it.
  const std::string cmp = loadedLibraries("render " + std::string(GP_SOURCE_DIR) +
                                          "/samples/nissibeach/nissibeach.gltf --size 64 -o " + out.string() +
                                          " --reference " + out.string());
  EXPECT_NE(cmp.find("libOpenImageIO"), std::string::npos);
}

// libdraco and libwebp live in modules opened only for files that use them: a PNG/JPEG
// render maps neither, a Draco or WebP file maps its own library and not the other.
TEST(ImagePaths, DracoAndWebpAreMappedOnlyForFilesThatUseThem) {
  const std::string out = (fs::path(GP_BINARY_DIR) / "image-paths-codecs.png").string();
  const std::string dir = std::string(GP_SOURCE_DIR) + "/tests/data/compressed/";
  const std::string plain = loadedLibraries("render " + std::string(GP_SOURCE_DIR) +
                                            "/samples/nissibeach/nissibeach.gltf --size 64 -o " + out);
  ASSERT_NE(plain.find("libOSMesa"), std::string::npos) << "the trace shows no library at all";
  EXPECT_EQ(plain.find("libdraco"), std::string::npos);
  EXPECT_EQ(plain.find("libwebp"), std::string::npos);
  const std::string meshopt = loadedLibraries("render " + dir + "sphere_meshopt.glb --size 64 -o " + out);
  EXPECT_EQ(meshopt.find("libdraco"), std::string::npos);
  EXPECT_EQ(meshopt.find("libwebp"), std::string::npos);
  const std::string draco = loadedLibraries("render " + dir + "sphere_draco.glb --size 64 -o " + out);
  EXPECT_NE(draco.find("libdraco"), std::string::npos);
  EXPECT_EQ(draco.find("libwebp"), std::string::npos);
  const std::string webp = loadedLibraries("render " + dir + "checker_webp.gltf --size 64 -o " + out);
  EXPECT_NE(webp.find("libwebp"), std::string::npos);
  EXPECT_EQ(webp.find("libdraco"), std::string::npos);
}

}  // namespace
}  // namespace gp
