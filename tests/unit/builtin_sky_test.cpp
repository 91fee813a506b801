// What the binary embeds of the built-in sky and the BRDF table (viewer/plan/builtin_sky.h,
// computed at build time by gp_bake_builtin) is what the functions compute at run time, to
// the bit; and a pbr render of a scene without an environment reads it: no faces baked, no
// prefilter or projection run, nothing read from or written to the cache.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "environment/sh9.h"
#include "loader.h"
#include "plan/builtin_sky.h"
#include "plan/environment_prep.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

TEST(BuiltinSky, TheEmbeddedLevelsAndCoefficientsAreTheComputedOnes) {
  std::vector<std::array<Image, 6>> levels;
  std::array<glm::dvec3, 9> sh;
  ASSERT_TRUE(embeddedBuiltinSky(&levels, &sh)) << "the binary embeds no built-in sky of this build's parameters";
  Environment env;
  env.faces = bakeBuiltinEnvironment(kBuiltinFaceSize);
  PrefilterInfo info;
  prefilterEnvironment(&env, PrefilterOptions{}, &info);
  ASSERT_TRUE(info.computed);
  ASSERT_EQ(levels.size(), env.rough_levels.size());
  for (size_t l = 0; l < levels.size(); ++l)
    for (size_t f = 0; f < 6; ++f) {
      SCOPED_TRACE("level " + std::to_string(l) + ", face " + std::to_string(f));
      EXPECT_EQ(levels[l][f].width, env.rough_levels[l][f].width);
      EXPECT_EQ(levels[l][f].channels, 3);
      EXPECT_TRUE(levels[l][f].pixelsf == env.rough_levels[l][f].pixelsf);
    }
  const SH9 computed = projectIrradianceSH(env.faces);
  for (size_t i = 0; i < 9; ++i) EXPECT_EQ(sh[i], computed[i]) << "coefficient " << i;
}

TEST(BuiltinSky, TheEmbeddedBrdfTableIsTheComputedOne) {
  BrdfTable embedded;
  ASSERT_TRUE(embeddedBrdfTable(&embedded));
  const BrdfTable computed = computeBrdfTable();
  EXPECT_EQ(embedded.size, kBrdfTableSize);
  EXPECT_TRUE(embedded.ab == computed.ab);
}

TEST(BuiltinSky, PbrWithoutAnEnvironmentComputesAndCachesNothing) {
  const fs::path cache = fs::temp_directory_path() / ("gp-builtin-sky-" + std::to_string(::getpid()));
  fs::remove_all(cache);
  fs::create_directories(cache);
  Scene scene;
  LoadError e;
  ASSERT_TRUE(loadScene(std::string(GP_SOURCE_DIR) + "/tests/data/builtin/sphere.gltf", LoadOptions{}, &scene, &e))
      << e.message;
  ASSERT_EQ(scene.env_kind, EnvKind::BuiltIn);
  RenderSettings s;
  s.part = 4;
  s.shading = Shading::Pbr;
  PrepareOptions o;
  o.cache_dir = cache.string();
  PrepareInfo info;
  prepareEnvironment(&scene, s, o, &info);
  ASSERT_TRUE(info.needs.builtin_cube && info.needs.irradiance_sh && info.needs.brdf_table);
  EXPECT_TRUE(info.builtin_embedded);
  EXPECT_FALSE(info.builtin_baked);
  EXPECT_FALSE(info.prefilter.computed);
  EXPECT_STREQ(info.irradiance, "embedded");
  EXPECT_STREQ(info.brdf_source, "embedded");
  ASSERT_TRUE(scene.environment.has_value());
  EXPECT_EQ(scene.environment->faces[0].width, 0) << "faces were baked";
  EXPECT_FALSE(scene.environment->rough_levels.empty());
  EXPECT_TRUE(scene.environment->irradiance_sh.has_value());
  EXPECT_TRUE(fs::is_empty(cache)) << "the cache was written";
  fs::remove_all(cache);
}

}  // namespace
}  // namespace gp
