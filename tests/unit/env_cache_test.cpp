// A batch's --env cache (loader/environment/env_cache.h) across the files of a batch, as the render front
// end uses it: the environment is decoded and prepared (prefiltered levels, irradiance
// coefficients) for the first file only, and copied into the cache once, not once per file.
#include <gtest/gtest.h>

#include <string>

#include "environment/env_cache.h"
#include "loader.h"
#include "plan/environment_prep.h"

namespace gp {
namespace {

TEST(EnvCache, LaterFilesReuseThePreparedEnvironmentWithoutCopyingItAgain) {
  RenderSettings rs;
  rs.shading = Shading::Pbr;  // the pbr model reads the prefiltered levels and the coefficients
  EnvironmentCache cache;
  LoadOptions lo;
  planLoad(rs, &lo);
  lo.env = GP_SOURCE_DIR "/samples/nissibeach";
  lo.env_size = 16;
  lo.env_cache = &cache;
  PrepareOptions po;  // no disk cache: what is not in the batch's cache is computed
  po.env_cache = &cache;
  for (int file = 0; file < 3; ++file) {
    SCOPED_TRACE("file " + std::to_string(file));
    Scene scene;
    LoadError e;
    ASSERT_TRUE(loadScene(GP_SOURCE_DIR "/tests/data/builtin/sphere.gltf", lo, &scene, &e)) << e.message;
    PrepareInfo info;
    prepareEnvironment(&scene, rs, po, &info);
    ASSERT_TRUE(info.needs.prefiltered && info.needs.irradiance_sh);
    ASSERT_TRUE(scene.environment);
    EXPECT_FALSE(scene.environment->key.empty());
    EXPECT_FALSE(scene.environment->rough_levels.empty());
    EXPECT_TRUE(scene.environment->irradiance_sh);
    // The first file prefilters and projects; the later ones find both in the cache.
    EXPECT_EQ(info.prefilter.computed, file == 0);
    EXPECT_EQ(std::string(info.irradiance), file == 0 ? "projected" : "light");
    EXPECT_EQ(cache.decodes(), 1);
    // Copied in: the decoded faces, then the levels and the coefficients, each once.
    EXPECT_EQ(cache.copies(), 3);
  }
}

}  // namespace
}  // namespace gp
