// The GGX prefilter for rough metals (loader/environment/prefilter.h) and its disk cache.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "environment/prefilter.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

Environment uniformEnvironment(int size, const std::array<float, 6>& face_values) {
  Environment env;
  for (size_t f = 0; f < 6; ++f) {
    Image& img = env.faces[f];
    img.width = img.height = size;
    img.channels = 3;
    img.pixelsf.assign(size_t(size) * size_t(size) * 3, face_values[f]);
  }
  return env;
}

float centre(const Image& img) {
  const int c = img.width / 2;
  return img.pixelsf[(size_t(c) * size_t(img.width) + size_t(c)) * 3];
}

PrefilterOptions smallOptions() {
  PrefilterOptions o;
  o.face_size = 32;
  o.levels = 5;
  o.samples = 32;
  return o;
}

TEST(EnvPrefilter, LevelsHalveAndAConstantEnvironmentStaysConstant) {
  Environment env = uniformEnvironment(64, {0.25f, 0.25f, 0.25f, 0.25f, 0.25f, 0.25f});
  PrefilterInfo info;
  prefilterEnvironment(&env, smallOptions(), &info);
  EXPECT_TRUE(info.computed);
  ASSERT_EQ(env.rough_levels.size(), 5u);
  for (size_t i = 0; i < 5; ++i)
    for (const Image& face : env.rough_levels[i]) {
      EXPECT_EQ(face.width, 32 >> i);
      for (float v : face.pixelsf) ASSERT_NEAR(v, 0.25f, 1e-4f) << "level " << i;
    }
}

// Only +Y is lit: the mirror level keeps the side faces black, rougher levels spread the
// light further down, so the side faces' centres brighten level by level.
TEST(EnvPrefilter, RoughnessSpreadsTheLight) {
  Environment env = uniformEnvironment(32, {0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f});
  PrefilterInfo info;
  prefilterEnvironment(&env, smallOptions(), &info);
  ASSERT_EQ(env.rough_levels.size(), 5u);
  EXPECT_EQ(centre(env.rough_levels[0][4]), 0.0f);
  EXPECT_NEAR(centre(env.rough_levels[0][2]), 1.0f, 1e-6f);
  // A side face's centre is 45 degrees from the lit face's edge: roughness 0.25 does not
  // reach that far, the rougher levels do, more and more.
  EXPECT_EQ(centre(env.rough_levels[1][4]), 0.0f);
  float previous = 0.0f;
  for (size_t i = 2; i < 5; ++i) {
    const float side = centre(env.rough_levels[i][4]);
    EXPECT_GT(side, previous) << "level " << i;
    previous = side;
  }
  for (size_t i = 1; i < 5; ++i) EXPECT_LT(centre(env.rough_levels[i][2]), 1.0f) << "level " << i;
  EXPECT_GT(previous, 0.04f) << "roughness 1 lights the horizon";
  EXPECT_LT(centre(env.rough_levels[4][3]), 0.02f) << "the floor sees no sky even when rough";
}

TEST(EnvPrefilter, LightOwnMipsAreKept) {
  Environment env = uniformEnvironment(8, {1, 1, 1, 1, 1, 1});
  env.rough_levels.resize(2);
  PrefilterInfo info;
  prefilterEnvironment(&env, smallOptions(), &info);
  EXPECT_FALSE(info.computed);
  EXPECT_EQ(env.rough_levels.size(), 2u);
}

TEST(EnvPrefilter, CacheRoundTripAndHash) {
  const fs::path dir = fs::path(GP_BINARY_DIR) / "test-out" / "env_prefilter_cache";
  std::error_code ec;
  fs::remove_all(dir, ec);
  Environment a = uniformEnvironment(16, {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f});
  PrefilterOptions o = smallOptions();
  o.cache_dir = dir.string();
  Environment b = a;
  PrefilterInfo info;
  prefilterEnvironment(&a, o, &info);
  EXPECT_TRUE(info.computed);
  ASSERT_FALSE(info.cache_file.empty());
  EXPECT_TRUE(fs::exists(info.cache_file));
  PrefilterInfo again;
  prefilterEnvironment(&b, o, &again);
  EXPECT_TRUE(again.from_cache);
  EXPECT_FALSE(again.computed);
  EXPECT_EQ(again.cache_file, info.cache_file);
  ASSERT_EQ(a.rough_levels.size(), b.rough_levels.size());
  for (size_t i = 0; i < a.rough_levels.size(); ++i)
    for (size_t f = 0; f < 6; ++f) EXPECT_EQ(a.rough_levels[i][f].pixelsf, b.rough_levels[i][f].pixelsf);
  // One changed texel is another environment.
  Environment c = uniformEnvironment(16, {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f});
  const uint64_t h = prefilterHash(c, o);
  c.faces[3].pixelsf[7] = 0.41f;
  EXPECT_NE(prefilterHash(c, o), h);
  o.samples = 16;
  EXPECT_NE(prefilterHash(uniformEnvironment(16, {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f}), o), h);
}

TEST(EnvPrefilter, EveryByteOfTheFacesChangesTheHash) {
  // 5 x 5 RGB 8-bit faces: 75 bytes, two 32-byte blocks of the four lanes and an 11-byte tail.
  Environment e;
  for (Image& f : e.faces) f = Image::eightBit(5, 5, 3, std::vector<uint8_t>(75, 100));
  const PrefilterOptions o = smallOptions();
  std::set<uint64_t> seen = {prefilterHash(e, o)};
  for (size_t face : {size_t(0), size_t(5)})
    for (size_t i = 0; i < 75; ++i) {
      Environment c = e;
      c.faces[face].pixels8[i] ^= 0x80;
      EXPECT_TRUE(seen.insert(prefilterHash(c, o)).second) << "face " << face << " byte " << i;
    }
}

TEST(EnvPrefilter, UnwritableCacheFallsBackSilently) {
  Environment env = uniformEnvironment(16, {1, 1, 1, 1, 1, 1});
  PrefilterOptions o = smallOptions();
  o.cache_dir = "/dev/null/gltf-preview";  // below a file: can be neither read nor created
  PrefilterInfo info;
  prefilterEnvironment(&env, o, &info);
  EXPECT_TRUE(info.computed);
  EXPECT_FALSE(info.from_cache);
  EXPECT_TRUE(info.cache_file.empty());
  EXPECT_EQ(env.rough_levels.size(), 5u);
}

TEST(EnvPrefilter, DefaultCacheDirFollowsXdg) {
  const char* old_xdg = std::getenv("XDG_CACHE_HOME");
  const std::string saved = old_xdg ? old_xdg : "";
  setenv("XDG_CACHE_HOME", "/tmp/xdg-test", 1);
  EXPECT_EQ(defaultCacheDir(), "/tmp/xdg-test/gltf-preview");
  unsetenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  if (home) {
    EXPECT_EQ(defaultCacheDir(), std::string(home) + "/.cache/gltf-preview");
  }
  if (old_xdg) setenv("XDG_CACHE_HOME", saved.c_str(), 1);
}

}  // namespace
}  // namespace gp
