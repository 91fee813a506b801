// --env DIR with .hdr faces: read as linear float through the image module, values above 1
// kept (high dynamic range end to end), in GL face order.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "loader.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

// A flat (not run-length encoded) Radiance RGBE file of one grey value.
void writeHdr(const fs::path& file, int size, double value) {
  std::ofstream out(file, std::ios::binary);
  out << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " << size << " +X " << size << "\n";
  int e = 0;
  const double m = std::frexp(value, &e);  // value = m * 2^e, m in [0.5, 1)
  const char texel[4] = {char(int(m * 256)), char(int(m * 256)), char(int(m * 256)), char(e + 128)};
  for (int i = 0; i < size * size; ++i) out.write(texel, 4);
}

TEST(EnvHdrFolder, HdrFacesStayLinearFloatAboveOne) {
  const fs::path d = fs::path(GP_BINARY_DIR) / "test-out" / "env_hdr_folder";
  fs::remove_all(d);
  fs::create_directories(d);
  const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  for (int f = 0; f < 6; ++f) writeHdr(d / (std::string("sky_") + names[f] + ".hdr"), 4, 1.0 + f);
  Environment env;
  std::string err;
  ASSERT_TRUE(loadEnvironmentFolder(d.string(), &env, &err)) << err;
  for (int f = 0; f < 6; ++f) {
    const Image& face = env.faces[size_t(f)];
    ASSERT_TRUE(face.isFloat()) << names[f];
    EXPECT_EQ(face.channels, 3);
    EXPECT_EQ(face.width, 4);
    // RGBE stores 8 mantissa bits: 1 + f within 1 %.
    EXPECT_NEAR(face.pixelsf[0], 1.0 + f, 0.01 * (1.0 + f)) << names[f];
  }
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// --env-size applies to a folder too: the faces are resampled once, in linear light.
TEST(EnvHdrFolder, EnvSizeResamplesAFolder) {
  Scene scene;
  LoadOptions o;
  o.env = std::string(GP_SOURCE_DIR) + "/tests/data/orientation";
  o.env_size = 16;
  LoadError e;
  ASSERT_TRUE(loadScene(std::string(GP_SOURCE_DIR) + "/tests/data/orientation/orientation.gltf", o, &scene, &e))
      << e.message;
  const Image& px = scene.environment->faces[0];
  EXPECT_EQ(px.width, 16);
  ASSERT_TRUE(px.isFloat());
  // The fixture's px face is full red above, half value below: linear 1.0 at the top row.
  EXPECT_NEAR(px.pixelsf[3 * 8 + 0], 1.0f, 1e-3f);
  EXPECT_NEAR(px.pixelsf[3 * 8 + 1], 0.0f, 1e-3f);
}

}  // namespace
}  // namespace gp
