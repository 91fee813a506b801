// Environments through the production renderer (docs/environments.md): --env-rotate's sense
// and its composition with the light's rotation, exposure and tone mapping before the one
// sRGB encode, rough metals, and a panorama file loaded by --env.
#include <gtest/gtest.h>

#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "gl_support.h"
#include "image/image.h"
#include "loader.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

// The orientation fixture's face hues in GL face order px nx py ny pz nz
// (tests/data/orientation/README.md): red, cyan, green, magenta, blue, yellow.
const glm::ivec3 kHue[6] = {{1, 0, 0}, {0, 1, 1}, {0, 1, 0}, {1, 0, 1}, {0, 0, 1}, {1, 1, 0}};

int faceOf(const uint8_t* p) {
  const int mx = std::max({int(p[0]), int(p[1]), int(p[2])});
  if (mx < 60) return -1;
  const glm::ivec3 on(p[0] > mx / 2, p[1] > mx / 2, p[2] > mx / 2);
  for (int f = 0; f < 6; ++f)
    if (on == kHue[f]) return f;
  return -1;
}

CameraPose lookAlong(glm::dvec3 dir, glm::dvec3 up = {0, 1, 0}, double fov_deg = 1.0) {
  CameraPose pose;
  pose.camera.yfov = glm::radians(fov_deg);
  pose.camera.znear = 0.01;
  pose.camera.zfar = 10.0;
  pose.world = glm::inverse(glm::lookAt(glm::dvec3(0.0), dir, up));
  return pose;
}

CameraPose fromPlusZ() {
  CameraPose pose;
  pose.camera.yfov = glm::radians(30.0);
  pose.camera.znear = 0.1;
  pose.camera.zfar = 100.0;
  pose.world = glm::inverse(glm::lookAt(glm::dvec3(0, 0, 4), glm::dvec3(0.0), glm::dvec3(0, 1, 0)));
  return pose;
}

std::vector<uint8_t> centrePixel(const Scene& scene, const RenderSettings& s, const CameraPose& pose) {
  std::string err;
  const test::Pixels px = test::render(scene, s, pose, 16, 16, &err);
  EXPECT_TRUE(err.empty()) << err;
  if (px.rgba.empty()) return {0, 0, 0, 0};
  return {px.at(8, 8), px.at(8, 8) + 4};
}

class EnvRender : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(test::ensureContext());
    scene_ = test::loadSource("tests/data/orientation/orientation.gltf");
    background_only_ = scene_;
    background_only_.instances.clear();
  }
  int backgroundFace(glm::dvec3 dir, double rotate_deg) {
    RenderSettings s = test::worksheetSettings();
    s.part = 2;
    s.env_rotate_deg = rotate_deg;
    return faceOf(centrePixel(background_only_, s, lookAlong(dir)).data());
  }
  Scene scene_, background_only_;
};

// --env-rotate 90 turns the environment counter-clockwise seen from above (+Y): what was seen
// toward +X (yaw -90) now lies toward -Z (yaw 0), i.e. looking toward -Z shows nx, the face
// previously seen looking toward +X; -90 brings px (previously toward -X) there instead.
TEST_F(EnvRender, EnvRotateSense) {
  EXPECT_EQ(backgroundFace({0, 0, -1}, 0.0), 5);
  EXPECT_EQ(backgroundFace({1, 0, 0}, 0.0), 1);
  EXPECT_EQ(backgroundFace({0, 0, -1}, 90.0), 1);
  EXPECT_EQ(backgroundFace({0, 0, -1}, -90.0), 0);
  EXPECT_EQ(backgroundFace({-1, 0, 0}, 90.0), 5) << "-Z moved on to -X";
  EXPECT_EQ(backgroundFace({0, 1, 0.01}, 90.0), 2) << "the rotation axis is +Y";
}

// The background and the mirror turn together: the sphere's centre, seen from +Z, reflects
// +Z (pz) before and, after --env-rotate 90, what was toward -X (px).
TEST_F(EnvRender, ReflectionsTurnWithTheBackground) {
  RenderSettings s = test::worksheetSettings();
  s.part = 3;
  EXPECT_EQ(faceOf(centrePixel(scene_, s, fromPlusZ()).data()), 4);
  s.env_rotate_deg = 90.0;
  EXPECT_EQ(faceOf(centrePixel(scene_, s, fromPlusZ()).data()), 0);
}

// Composed with the light's rotation: the world direction is turned first, then the lookup
// rule applies transpose(R) to the x-negated direction. With R = 90 degrees about +Y, -Z alone
// reads the px slot; with --env-rotate 90 as well it reads nz again (the x negation makes the
// light's rotation turn the other way in world space).
TEST_F(EnvRender, EnvRotateComposesWithTheLightRotation) {
  const double h = std::sqrt(0.5);
  background_only_.environment->rotation = glm::dquat(h, 0.0, h, 0.0);
  EXPECT_EQ(backgroundFace({0, 0, -1}, 0.0), 0);
  EXPECT_EQ(backgroundFace({0, 0, -1}, 90.0), 5);
}

// The fixture's full-value red (upper half of px, seen toward -X slightly up) is linear 1.0.
TEST_F(EnvRender, ExposureAndToneMapActBeforeTheEncode) {
  const CameraPose pose = lookAlong(glm::normalize(glm::dvec3(-1, 0.2, 0)));
  RenderSettings s = test::worksheetSettings();
  s.part = 2;
  const auto plain = centrePixel(background_only_, s, pose);
  EXPECT_GE(plain[0], 254);
  s.exposure = -1.0f;  // 0.5 linear: sRGB 188
  const auto half = centrePixel(background_only_, s, pose);
  EXPECT_NEAR(half[0], 188, 2);
  EXPECT_LE(half[1], 1);
  s.exposure = 0.0f;
  s.tone_map = ToneMap::Neutral;  // PBR Neutral of (1, 0, 0) is (0.880, 0.0156, 0.0156)
  const auto neutral = centrePixel(background_only_, s, pose);
  EXPECT_NEAR(neutral[0], 242, 2);
  EXPECT_NEAR(neutral[1], 33, 2);
  EXPECT_NEAR(neutral[2], 33, 2);
  s.tone_map = ToneMap::Clamp;
  EXPECT_EQ(centrePixel(background_only_, s, pose), plain);
}

// Defaults (exposure 0, tone map none) compile the very variant of before: no define added.
TEST(EnvKey, DefaultsAddNoDefine) {
  ShaderKey k;
  EXPECT_EQ(k.defines().find("EXPOSURE"), std::string::npos);
  EXPECT_EQ(k.defines().find("TONEMAP"), std::string::npos);
  EXPECT_EQ(k.defines().find("ENV_ROUGH"), std::string::npos);
  k.tone_map = ToneMap::Neutral;
  k.exposure = true;
  EXPECT_NE(k.defines().find("#define TONEMAP_NEUTRAL\n"), std::string::npos);
  EXPECT_NE(k.defines().find("#define EXPOSURE\n"), std::string::npos);
}

Environment solidLevels(Environment env, int levels, glm::vec3 rough_colour) {
  env.rough_levels.clear();
  for (int i = 0; i < levels; ++i) {
    std::array<Image, 6> level;
    for (auto& f : level) {
      f.width = f.height = 16 >> i;
      f.channels = 3;
      f.pixelsf.resize(size_t(f.width) * size_t(f.width) * 3);
      for (size_t p = 0; p < f.pixelsf.size(); ++p) f.pixelsf[p] = i == 0 ? 0.0f : rough_colour[int(p % 3)];
    }
    env.rough_levels.push_back(std::move(level));
  }
  return env;
}

// Roughness 1 reads the last level only (here solid green); roughness 0 keeps the mirror's
// variant and its pixels exactly, --roughness or not.
TEST_F(EnvRender, RoughMetalsReadThePrefilteredLevels) {
  Scene rough = scene_;
  rough.environment = solidLevels(*scene_.environment, 5, {0.0f, 0.5f, 0.0f});
  RenderSettings s = test::worksheetSettings();
  s.part = 3;
  std::string err;
  const test::Pixels mirror = test::render(rough, s, fromPlusZ(), 32, 32, &err);
  ASSERT_TRUE(err.empty()) << err;
  s.roughness = true;
  const test::Pixels mirror_with_flag = test::render(rough, s, fromPlusZ(), 32, 32, &err);
  EXPECT_EQ(mirror.rgba, mirror_with_flag.rgba) << "the fixture's material has roughness 0";
  rough.materials[0].roughness_factor = 1.0f;
  const auto green = centrePixel(rough, s, fromPlusZ());
  EXPECT_NEAR(green[1], 188, 2);
  EXPECT_LE(green[0], 1);
  s.roughness = false;  // off by default: the same material is a perfect mirror
  EXPECT_EQ(faceOf(centrePixel(rough, s, fromPlusZ()).data()), 4);
}

// A light's own mips may be 8-bit sRGB (or mix with RGBD float levels): all upload as one
// float format, so the chain stays complete and roughness 1 reads the last level's grey.
TEST_F(EnvRender, EightBitLightMipsAreUsable) {
  Scene rough = scene_;
  rough.environment->rough_levels.clear();
  rough.environment->rough_levels.push_back(rough.environment->faces);  // 64 px, 8-bit sRGB
  for (int size = 32; size >= 8; size /= 2) {
    std::array<Image, 6> level;
    for (auto& f : level) {
      f.width = f.height = size;
      f.channels = 3;
      f.srgb = true;
      f.pixels8.assign(size_t(size) * size_t(size) * 3, 188);
    }
    rough.environment->rough_levels.push_back(std::move(level));
  }
  rough.materials[0].roughness_factor = 1.0f;
  RenderSettings s = test::worksheetSettings();
  s.part = 3;
  s.roughness = true;
  const auto grey = centrePixel(rough, s, fromPlusZ());
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(grey[size_t(c)], 188, 2) << "channel " << c;
}

// --env FILE.png: a panorama marked by pixel index (centre column red, a quarter turn right
// green), read through the image module and drawn as the background.
TEST(EnvPanoramaRender, PanoramaFileFeedsTheLookup) {
  ASSERT_TRUE(test::ensureContext());
  const int w = 256, h = 128;
  std::vector<uint8_t> px(size_t(w) * h * 3, 0);
  for (int j = h / 2 - 8; j < h / 2 + 8; ++j)
    for (int i = 0; i < 16; ++i) {
      px[(size_t(j) * w + size_t(w / 2 - 8 + i)) * 3 + 0] = 255;
      px[(size_t(j) * w + size_t(3 * w / 4 - 8 + i)) * 3 + 1] = 255;
    }
  const fs::path dir = fs::path(GP_BINARY_DIR) / "test-out" / "env_panorama_render";
  fs::create_directories(dir);
  const std::string file = (dir / "marks.png").string();
  std::string err;
  ASSERT_TRUE(writeImage(file, w, h, 3, px.data(), &err)) << err;
  Scene scene = test::loadSource("tests/data/orientation/orientation.gltf", file);
  ASSERT_EQ(scene.env_kind, EnvKind::Cube);
  EXPECT_EQ(scene.environment->faces[0].width, w / 4) << "default face size: width / 4";
  EXPECT_TRUE(scene.environment->faces[0].isFloat());
  scene.instances.clear();
  RenderSettings s = test::worksheetSettings();
  s.part = 2;
  const auto minus_z = centrePixel(scene, s, lookAlong({0, 0, -1}));
  EXPECT_GE(minus_z[0], 250);
  EXPECT_LE(minus_z[1], 5);
  const auto plus_x = centrePixel(scene, s, lookAlong({1, 0, 0}));
  EXPECT_GE(plus_x[1], 250);
  EXPECT_LE(plus_x[0], 5);
  const auto minus_x = centrePixel(scene, s, lookAlong({-1, 0, 0}));
  EXPECT_LE(std::max(minus_x[0], minus_x[1]), 5);
}

}  // namespace
}  // namespace gp
