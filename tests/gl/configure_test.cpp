// Renderer::configure (the window's part, background, tangent frame and shading keys): the
// scene of setScene under other settings draws the picture a fresh setScene with those
// settings draws, byte for byte, without uploading its geometry or cube again; a second round
// of the same settings uploads nothing at all.
#include <gtest/gtest.h>

#include <functional>

#include "gl/gl.h"
#include "gl_support.h"
#include "gltf/tangents.h"
#include "plan/environment_prep.h"
#include "render/offscreen.h"

namespace gp {
namespace {

constexpr int kSize = 48;

RenderSettings settingsOf(int part, Shading shading, TangentFrameRequest tangents, BackgroundMode bg,
                          bool roughness = false) {
  RenderSettings s;
  s.part = part;
  s.shading = shading;
  s.tangent_frame = tangents;
  s.background.mode = bg;
  s.roughness = roughness;
  return s;
}

// What the window's keys go through (1-4, B, N, T, P), and --roughness.
std::vector<RenderSettings> keySettings() {
  using T = TangentFrameRequest;
  const Shading W = Shading::Worksheet;
  const BackgroundMode env = BackgroundMode::Env, colour = BackgroundMode::Color;
  return {settingsOf(1, W, T::Auto, colour), settingsOf(2, W, T::Auto, env),
          settingsOf(3, W, T::Auto, env), settingsOf(4, W, T::Auto, env),
          settingsOf(4, W, T::Auto, colour), settingsOf(4, W, T::Worksheet, env),
          settingsOf(4, W, T::Uv, env), settingsOf(4, W, T::Gltf, env),
          settingsOf(4, Shading::Pbr, T::Auto, env), settingsOf(4, Shading::Auto, T::Auto, env),
          settingsOf(3, W, T::Uv, env, true), settingsOf(1, Shading::Pbr, T::Auto, colour)};
}

std::vector<uint8_t> draw(Renderer& r, const Scene& scene) {
  OffscreenTarget target;
  std::string err;
  EXPECT_TRUE(target.create(kSize, kSize, 0, &err)) << err;
  const CameraPose pose = autoCamera(worldBoundingSphere(scene), 1.0);
  r.draw(cameraMatrices(pose, kSize, kSize, r.reversedZ()), target.drawFramebuffer(), kSize, kSize);
  return target.readRgba();
}

std::string describe(const RenderSettings& s) {
  return "part " + std::to_string(s.part) + ", shading " + std::to_string(int(s.shading)) + ", tangents " +
         std::to_string(int(s.tangent_frame)) + ", background " + std::to_string(int(s.background.mode)) +
         (s.roughness ? ", roughness" : "");
}

// `edit` changes each load of `path` the same way (the fresh one too). `pictures`: the first
// round's, one per keySettings().
void checkScene(const std::string& path, const std::function<void(Scene*)>& edit = {},
                std::vector<std::vector<uint8_t>>* first_round = nullptr) {
  SCOPED_TRACE(path);
  ASSERT_TRUE(test::ensureContext());
  std::string err;
  // Loaded as the window loads (for every key: the maps of pbr too).
  auto load = [&] {
    LoadOptions o;
    planLoad(settingsOf(4, Shading::Pbr, TangentFrameRequest::Auto, BackgroundMode::Env), &o);
    Scene s;
    LoadError e;
    EXPECT_TRUE(loadScene(std::string(GP_SOURCE_DIR) + "/" + path, o, &s, &e)) << e.message;
    if (edit) edit(&s);
    return s;
  };
  Scene scene = load();
  const std::vector<RenderSettings> keys = keySettings();
  PrepareInfo info;
  RenderSettings first = test::worksheetSettings();
  prepareEnvironment(&scene, first, PrepareOptions{}, &info);
  Renderer kept;
  ASSERT_TRUE(kept.init(&err) && kept.setScene(scene, first, &err)) << err;
  const Renderer::Uploads at_scene = kept.uploads();
  ASSERT_GT(at_scene.meshes, 0);
  Renderer::Uploads after_round;
  std::vector<std::vector<uint8_t>> pictures;
  for (int round = 0; round < 2; ++round)
    for (size_t i = 0; i < keys.size(); ++i) {
      const RenderSettings& s = keys[i];
      SCOPED_TRACE("round " + std::to_string(round + 1) + ", " + describe(s));
      // As the window does: the document prepares what the settings read, then the renderer.
      prepareEnvironment(&scene, s, PrepareOptions{}, &info);
      ASSERT_TRUE(kept.configure(s, &err)) << err;
      const std::vector<uint8_t> px = draw(kept, scene);
      const Renderer::Uploads& u = kept.uploads();
      EXPECT_EQ(u.meshes, at_scene.meshes);
      EXPECT_EQ(u.environments, at_scene.environments);
      if (round == 0) {
        // A fresh renderer and a fresh load with these settings draw the same picture.
        Scene fresh_scene = load();
        prepareEnvironment(&fresh_scene, s, PrepareOptions{}, &info);
        Renderer fresh;
        ASSERT_TRUE(fresh.init(&err) && fresh.setScene(fresh_scene, s, &err)) << err;
        EXPECT_TRUE(px == draw(fresh, fresh_scene)) << "configure's picture is not the fresh render's";
        pictures.push_back(px);
      } else {
        EXPECT_TRUE(px == pictures[i]) << "the second round's picture differs from the first's";
        EXPECT_EQ(u.vertex_attributes, after_round.vertex_attributes);
        EXPECT_EQ(u.textures, after_round.textures);
        EXPECT_EQ(u.prefiltered, after_round.prefiltered);
        EXPECT_EQ(u.brdf_tables, after_round.brdf_tables);
      }
      if (round == 0 && i + 1 == keys.size()) after_round = u;
    }
  if (first_round) *first_round = pictures;
  // Let llvmpipe finish before the targets and renderers go (see leave_out_test.cpp).
  glFinish();
}

TEST(Configure, WorksheetNormalMapAndCube) { checkScene("samples/worksheet/worksheet.gltf"); }
// No sample has TANGENT: the worksheet's sphere gets one that is not its UV frame (the
// tangent turned round, the bitangent kept), so that gltf and uv draw differently and each
// must read its own data.
TEST(Configure, GltfAndUvTangentFrames) {
  std::vector<std::vector<uint8_t>> pictures;
  checkScene(
      "samples/worksheet/worksheet.gltf", [](Scene* s) {
        for (Mesh& m : s->meshes)
          for (Primitive& p : m.primitives) {
            p.tangents = generateUvTangents(p);
            for (glm::vec4& t : p.tangents) t = -t;
          }
      },
      &pictures);
  ASSERT_EQ(pictures.size(), keySettings().size());
  EXPECT_TRUE(pictures[6] != pictures[7]) << "the uv and gltf frames draw the same: the test proves nothing";
}
TEST(Configure, RoughMetals) { checkScene("samples/rough/rough.gltf"); }
TEST(Configure, PbrSpheres) { checkScene("samples/pbr/pbr_spheres.gltf"); }
TEST(Configure, SecondTextureCoordinateSet) { checkScene("tests/data/assets/texcoord1.gltf"); }
// pbr packs roughness, metal and occlusion into the alpha of the normal, emissive and base
// colour textures the worksheet keys uploaded without them: the switch uploads them again.
TEST(Configure, MapsPackedIntoAnotherTexturesAlpha) { checkScene("tests/data/assets/packed_maps.gltf"); }

// Loaded for the worksheet (the pbr maps not decoded), the packed scene cannot switch to pbr:
// configure says which image it lacks, and reads no texel that is not there.
TEST(Configure, APackedMapNotDecodedIsAnError) {
  ASSERT_TRUE(test::ensureContext());
  Scene s = test::loadSource("tests/data/assets/packed_maps.gltf");
  ASSERT_TRUE(s.images[1].pixels8.empty()) << "the worksheet load decoded the metallicRoughness map";
  const RenderSettings pbr = settingsOf(4, Shading::Pbr, TangentFrameRequest::Auto, BackgroundMode::Env);
  PrepareInfo info;
  prepareEnvironment(&s, pbr, PrepareOptions{}, &info);
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err) && r.setScene(s, test::worksheetSettings(), &err)) << err;
  EXPECT_FALSE(r.configure(pbr, &err));
  EXPECT_NE(err.find("has no decoded texels"), std::string::npos) << err;
  glFinish();
}

TEST(Configure, NeedsAScene) {
  ASSERT_TRUE(test::ensureContext());
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err)) << err;
  EXPECT_FALSE(r.configure(test::worksheetSettings(), &err));
  EXPECT_NE(err.find("setScene"), std::string::npos) << err;
}

}  // namespace
}  // namespace gp
