// What a texture costs in memory (docs/performance.md).
// Each texture's levels are allocated once, all of them, before any is written
// (viewer/render/renderer.cpp LevelWriter, ARB_texture_storage): left to guess the level count
// from the first level, Mesa allocated textures again when the rest arrived (50 MB more at the
// peak of a DamagedHelmet-sized render, docs/performance.md). Every uploaded texture is
// immutable and has exactly the levels it was given: the 2D textures and the environment cube
// their full chains, the prefiltered cube its roughness levels.
// A one-shot front end (render, thumbnail) lets setScene free each image's texels once they
// are uploaded (Renderer::freeImagesOnUpload): the picture is the same, the texels are gone,
// and a later configure that would need another image fails instead of uploading nothing.
#include <gtest/gtest.h>

#include "gl/gl.h"
#include "gl_support.h"
#include "plan/environment_prep.h"
#include "render/offscreen.h"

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

std::vector<uint8_t> drawOnce(Renderer& r, const Scene& scene) {
  OffscreenTarget target;
  std::string err;
  EXPECT_TRUE(target.create(32, 32, 0, &err)) << err;
  const CameraPose pose = autoCamera(worldBoundingSphere(scene), 1.0);
  r.draw(cameraMatrices(pose, 32, 32, r.reversedZ()), target.drawFramebuffer(), 32, 32);
  std::vector<uint8_t> px = target.readRgba();
  glFinish();
  return px;
}

TEST(TextureMemory, FreedImagesGiveTheSamePictureAndCannotBeUploadedAgain) {
  ASSERT_TRUE(test::ensureContext());
  std::string err;
  // Part 3 reads the base colour only: Part 4 would need the normal map, not uploaded yet.
  RenderSettings part3 = test::worksheetSettings();
  part3.part = 3;
  const char* kScene = "tests/data/NormalTangentMirrorTest/NormalTangentMirrorTest.glb";
  Scene kept = test::loadSource(kScene);
  Renderer plain;
  ASSERT_TRUE(plain.init(&err) && plain.setScene(kept, part3, &err)) << err;
  const std::vector<uint8_t> want = drawOnce(plain, kept);

  Scene scene = test::loadSource(kScene);
  const int base = scene.materials[0].base_color_texture.image, normal = scene.materials[0].normal_texture.image;
  ASSERT_GE(base, 0);
  ASSERT_GE(normal, 0);
  ASSERT_NE(base, normal);
  ASSERT_FALSE(scene.images[size_t(base)].pixels8.empty());
  Renderer r;
  ASSERT_TRUE(r.init(&err)) << err;
  r.freeImagesOnUpload(&scene);
  ASSERT_TRUE(r.setScene(scene, part3, &err)) << err;
  EXPECT_NE(r.textureId(base), 0u);
  EXPECT_TRUE(scene.images[size_t(base)].pixels8.empty()) << "the uploaded image kept its texels";
  EXPECT_GT(scene.images[size_t(base)].width, 0) << "its size is still known";
  EXPECT_EQ(drawOnce(r, scene), want) << "freeing the texels changed the picture";

  // The normal map was decoded but not uploaded (Part 3): it keeps its texels, and Part 4
  // uploads it. Freed once uploaded, a fresh image of it is needed again...
  EXPECT_FALSE(scene.images[size_t(normal)].pixels8.empty());
  RenderSettings part4 = test::worksheetSettings();
  ASSERT_TRUE(r.configure(part4, &err)) << err;
  EXPECT_TRUE(scene.images[size_t(normal)].pixels8.empty());
  // ... and a texture freed before its upload is refused by name.
  Scene other = test::loadSource(kScene);
  Renderer r2;
  ASSERT_TRUE(r2.init(&err)) << err;
  r2.freeImagesOnUpload(&other);
  ASSERT_TRUE(r2.setScene(other, part3, &err)) << err;
  std::vector<uint8_t>().swap(other.images[size_t(normal)].pixels8);
  EXPECT_FALSE(r2.configure(part4, &err));
  EXPECT_NE(err.find("image " + std::to_string(normal) + " was freed"), std::string::npos) << err;
  glFinish();
}

}  // namespace
}  // namespace gp
