// What each sample compiles, binds and decodes: only the variants a scene uses, no cube
// sampler without a cube environment, no bump code and nothing on unit 1 without a normal map.
#include <gtest/gtest.h>

#include <algorithm>

#include "gl/gl.h"
#include "gl_support.h"
#include "render/offscreen.h"

namespace gp {
namespace {

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

struct Frame {
  Renderer renderer;
  std::vector<ShaderKey> keys;
  GLint unit1 = -1;  // texture bound to unit 1 after a frame
};

void renderOnce(const Scene& scene, int part, Frame* s) {
  ASSERT_TRUE(test::ensureContext());
  std::string err;
  ASSERT_TRUE(s->renderer.init(&err)) << err;
  RenderSettings rs = test::worksheetSettings();
  rs.part = part;
  ASSERT_TRUE(s->renderer.setScene(scene, rs, &err)) << err;
  OffscreenTarget target;
  ASSERT_TRUE(target.create(32, 32, 0, &err)) << err;
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, 0);
  CameraPose pose = autoCamera(worldBoundingSphere(scene), 1.0);
  s->renderer.draw(cameraMatrices(pose, 32, 32, s->renderer.reversedZ()), target.drawFramebuffer(), 32, 32);
  glActiveTexture(GL_TEXTURE1);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &s->unit1);
  glActiveTexture(GL_TEXTURE0);
  // Let llvmpipe finish the frame before its target goes: a pending draw into a deleted
  // framebuffer crashes it when the context is destroyed at exit.
  glFinish();
  s->keys = s->renderer.compiledKeys();
}

const ShaderKey* meshKey(const std::vector<ShaderKey>& keys) {
  for (const auto& k : keys)
    if (k.normal_map || k.texcoord || k.base_color_map) return &k;
  return keys.empty() ? nullptr : &keys.front();
}

TEST(LeaveOut, WorksheetPart4CompilesMeshAndBackgroundVariants) {
  const Scene scene = test::loadSource("samples/worksheet/worksheet.gltf");
  Frame s;
  renderOnce(scene, 4, &s);
  ASSERT_EQ(s.keys.size(), 2u);  // the bump-mapped mirror and the background quad
  const ShaderKey* mesh = meshKey(s.keys);
  ASSERT_TRUE(mesh && mesh->normal_map && mesh->tangent_worksheet);
  const auto u = s.renderer.activeUniforms(*mesh);
  EXPECT_TRUE(has(u, "u_normal_map"));
  EXPECT_TRUE(has(u, "u_env"));
  EXPECT_NE(s.unit1, 0);  // the normal map is on unit 1
  const ShaderKey bg = backgroundKey(EnvKind::Cube);
  const auto ub = s.renderer.activeUniforms(bg);
  EXPECT_TRUE(has(ub, "u_mtex"));
  EXPECT_FALSE(has(ub, "u_normal_map"));
}

TEST(LeaveOut, Part3HasNoBumpCodeAndNothingOnUnit1) {
  const Scene scene = test::loadSource("samples/worksheet/worksheet.gltf");
  Frame s;
  renderOnce(scene, 3, &s);
  ASSERT_EQ(s.keys.size(), 1u);  // mesh and background share the plain mirror variant
  EXPECT_FALSE(s.keys[0].normal_map);
  const auto u = s.renderer.activeUniforms(s.keys[0]);
  EXPECT_FALSE(has(u, "u_normal_map"));
  EXPECT_FALSE(has(u, "u_normal_scale"));
  EXPECT_EQ(s.unit1, 0);
}

TEST(LeaveOut, EnvNoneHasNoCubeSamplerAndNoBackgroundPass) {
  const Scene scene = test::loadSource("samples/worksheet/worksheet.gltf", "none");
  EXPECT_EQ(scene.decoded_images, 1);  // the normal map only: no face decoded
  Frame s;
  renderOnce(scene, 4, &s);
  ASSERT_EQ(s.keys.size(), 1u);  // no background variant
  const auto u = s.renderer.activeUniforms(s.keys[0]);
  EXPECT_FALSE(has(u, "u_env"));
  EXPECT_TRUE(has(u, "u_background_linear"));
}

TEST(LeaveOut, BuiltInEnvironmentHasNoCubeTextureAndNoDecode) {
  const Scene scene = test::loadSource("tests/data/builtin/sphere.gltf");
  EXPECT_EQ(scene.decoded_images, 0);
  Frame s;
  renderOnce(scene, 4, &s);
  ASSERT_EQ(s.keys.size(), 1u);  // no normal map: the mesh and the quad share one variant
  EXPECT_EQ(s.keys[0].env, EnvKind::BuiltIn);
  const auto u = s.renderer.activeUniforms(s.keys[0]);
  EXPECT_FALSE(has(u, "u_env"));
  EXPECT_FALSE(has(u, "u_normal_map"));
  EXPECT_EQ(s.unit1, 0);
}

}  // namespace
}  // namespace gp
