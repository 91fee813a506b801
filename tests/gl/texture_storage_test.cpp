// Each texture's levels are allocated once, all of them, before any is written
// (viewer/render/renderer.cpp LevelWriter, ARB_texture_storage): left to guess the level count
// from the first level, Mesa allocated textures again when the rest arrived (50 MB more at the
// peak of a DamagedHelmet-sized render, docs/performance.md). Every uploaded texture is
// immutable and has exactly the levels it was given: the 2D textures and the environment cube
// their full chains, the prefiltered cube its roughness levels.
#include <gtest/gtest.h>

#include "gl/gl.h"
#include "gl_support.h"
#include "plan/environment_prep.h"

namespace gp {
namespace {

// GL_TEXTURE_IMMUTABLE_LEVELS (GL 4.3) is not in the 3.3 loader: `levels` counts the levels
// that have a width, up to the first that has none.
struct Storage {
  GLint immutable = 0, levels = 0, width = 0;
};

Storage storageOf(GLenum target, GLuint id) {
  Storage s;
  glBindTexture(target, id);
  glGetTexParameteriv(target, GL_TEXTURE_IMMUTABLE_FORMAT, &s.immutable);
  const GLenum face = target == GL_TEXTURE_CUBE_MAP ? GL_TEXTURE_CUBE_MAP_POSITIVE_X : target;
  glGetTexLevelParameteriv(face, 0, GL_TEXTURE_WIDTH, &s.width);
  for (GLint w = s.width; w > 0 && s.levels < 32; ++s.levels) glGetTexLevelParameteriv(face, s.levels + 1, GL_TEXTURE_WIDTH, &w);
  glBindTexture(target, 0);
  return s;
}

int fullChain(int width) {
  int n = 1;
  for (; width > 1; width /= 2) ++n;
  return n;
}

TEST(TextureStorage, TexturesAndTheCubeHoldTheirFullChainsAllocatedOnce) {
  ASSERT_TRUE(test::ensureContext());
  Scene scene = test::loadSource("samples/worksheet/worksheet.gltf");
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err) && r.setScene(scene, test::worksheetSettings(), &err)) << err;
  const int image = scene.materials[0].normal_texture.image;
  ASSERT_NE(r.textureId(image), 0u);
  const Storage t = storageOf(GL_TEXTURE_2D, r.textureId(image));
  EXPECT_EQ(t.immutable, GL_TRUE) << "the normal map's levels were not allocated at once";
  EXPECT_EQ(t.width, scene.images[size_t(image)].width);
  EXPECT_EQ(t.levels, fullChain(t.width));
  ASSERT_NE(r.environmentTexture(), 0u);
  const Storage c = storageOf(GL_TEXTURE_CUBE_MAP, r.environmentTexture());
  EXPECT_EQ(c.immutable, GL_TRUE) << "the cube's levels were not allocated at once";
  EXPECT_EQ(c.width, scene.environment->faces[0].width);
  EXPECT_EQ(c.levels, fullChain(c.width));
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST(TextureStorage, ThePrefilteredCubeHoldsItsRoughnessLevels) {
  ASSERT_TRUE(test::ensureContext());
  Scene scene = test::loadSource("samples/pbr/pbr_metal_r050.gltf");
  RenderSettings s = test::worksheetSettings();
  s.shading = Shading::Pbr;
  PrepareInfo info;
  prepareEnvironment(&scene, s, PrepareOptions{}, &info);
  ASSERT_FALSE(scene.environment->rough_levels.empty());
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err) && r.setScene(scene, s, &err)) << err;
  ASSERT_NE(r.roughEnvironmentTexture(), 0u);
  const Storage p = storageOf(GL_TEXTURE_CUBE_MAP, r.roughEnvironmentTexture());
  EXPECT_EQ(p.immutable, GL_TRUE) << "the prefiltered cube's levels were not allocated at once";
  EXPECT_EQ(p.width, scene.environment->rough_levels[0][0].width);
  EXPECT_EQ(p.levels, GLint(scene.environment->rough_levels.size()));
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

}  // namespace
}  // namespace gp
