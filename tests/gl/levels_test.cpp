// The finest useful level (viewer/plan/levels.h): images decoded at that level render
// within the baseline tolerance of the full images (conventions.md: at most 0.1 % of pixels
// over 5/255), and a level past the bound would not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "gl_support.h"
#include "loader.h"
#include "plan/levels.h"

namespace gp {
namespace {

constexpr int kSize = 24;

Scene load(const std::function<std::vector<int>(const Scene&)>& levels) {
  Scene scene;
  LoadError e;
  LoadOptions o;
  o.image_levels = levels;
  EXPECT_TRUE(loadScene(std::string(GP_SOURCE_DIR) + "/samples/worksheet/worksheet.gltf", o, &scene, &e)) << e.message;
  return scene;
}

CameraPose poseOf(const Scene& scene) {
  std::vector<NamedPose> poses;
  std::string err;
  EXPECT_TRUE(selectCameras(scene, "", 1.0, &poses, &err)) << err;
  return poses.empty() ? CameraPose{} : poses.front().pose;
}

std::vector<int> levelsFor(const Scene& scene) {
  const CameraMatrices m = cameraMatrices(poseOf(scene), kSize, kSize, true);
  return finestUsefulLevels(scene, {{m.view, m.proj, kSize, kSize}});
}

// Share of pixels with an RGB channel more than 5/255 apart, in %.
double overPercent(const test::Pixels& a, const test::Pixels& b) {
  size_t over = 0;
  for (size_t p = 0; p < a.rgba.size(); p += 4)
    for (size_t c = 0; c < 3; ++c)
      if (std::abs(int(a.rgba[p + c]) - int(b.rgba[p + c])) > 5) {
        ++over;
        break;
      }
  return 100.0 * double(over) / double(a.rgba.size() / 4);
}

TEST(Levels, ReducedNormalMapRendersWithinTheBaselineTolerance) {
  const Scene full = load(nullptr);
  ASSERT_FALSE(full.materials.empty());
  const int normal = full.materials[0].normal_texture.image;
  ASSERT_GE(normal, 0);
  const std::vector<int> levels = levelsFor(full);
  ASSERT_EQ(levels.size(), full.images.size());
  // The 512 x 256 normal map on a sphere 24 samples wide: some levels are never read.
  ASSERT_GE(levels[size_t(normal)], 1);
  const Scene reduced = load([&](const Scene&) { return levels; });
  const Image& img = reduced.images[size_t(normal)];
  EXPECT_EQ(img.level, levels[size_t(normal)]);
  EXPECT_EQ(img.width, full.images[size_t(normal)].width >> img.level);
  EXPECT_EQ(img.height, full.images[size_t(normal)].height >> img.level);

  RenderSettings rs;
  rs.part = 4;
  std::string err;
  const test::Pixels a = test::render(full, rs, poseOf(full), kSize, kSize, &err);
  ASSERT_FALSE(a.rgba.empty()) << err;
  const test::Pixels b = test::render(reduced, rs, poseOf(reduced), kSize, kSize, &err);
  ASSERT_FALSE(b.rgba.empty()) << err;
  EXPECT_LE(overPercent(a, b), 0.1);

  // Three levels coarser than the bound: the bumps blur, and the picture shows it.
  std::vector<int> coarse = levels;
  coarse[size_t(normal)] += 3;
  const Scene blurred = load([&](const Scene&) { return coarse; });
  const test::Pixels c = test::render(blurred, rs, poseOf(blurred), kSize, kSize, &err);
  ASSERT_FALSE(c.rgba.empty()) << err;
  EXPECT_GT(overPercent(a, c), 0.1);
}

// The worksheet sample, its normal map's reference and the level bound of that map (0 where
// the sample lacks the map; the callers assert at least 1).
struct NormalMapBound {
  Scene full;
  TextureRef normal;
  int bound = 0;
};

NormalMapBound normalMapBound() {
  NormalMapBound b;
  b.full = load(nullptr);
  EXPECT_FALSE(b.full.materials.empty());
  if (b.full.materials.empty()) return b;
  b.normal = b.full.materials[0].normal_texture;
  EXPECT_TRUE(b.normal.present());
  if (b.normal.present()) b.bound = levelsFor(b.full)[size_t(b.normal.image)];
  return b;
}

// pbr's textures are bounded as the worksheet's are: the worksheet's normal map moved to each
// of metallicRoughness, occlusion and emissive in turn gets the level it had as a normal map
// (whose render at that level the test above holds to the baseline tolerance).
TEST(Levels, PbrTexturesAreBoundedLikeTheNormalMap) {
  const NormalMapBound b = normalMapBound();
  ASSERT_GE(b.bound, 1);
  auto moved = [&](TextureRef Material::*slot) {
    Scene s = b.full;
    for (Material& m : s.materials) {
      m.normal_texture = TextureRef{};
      m.base_color_texture = TextureRef{};
      m.*slot = b.normal;
    }
    return s;
  };
  for (TextureRef Material::*slot :
       {&Material::metallic_roughness_texture, &Material::occlusion_texture, &Material::emissive_texture})
    EXPECT_EQ(levelsFor(moved(slot))[size_t(b.normal.image)], b.bound);
}

// The triangles' part of the bound is shared by the images read through one texture
// coordinate set, each scaled by its own texel density: a copy of the normal map read with
// KHR_texture_transform's scale 4 (16 times the texels per UV area) is two levels coarser,
// and one read through a TEXCOORD_1 the primitive lacks is never sampled (level 0).
TEST(Levels, EachImageScalesTheSharedBoundByItsOwnTexelDensity) {
  const NormalMapBound b = normalMapBound();
  ASSERT_GE(b.bound, 1);
  Scene s = b.full;
  const int scaled = int(s.image_sizes.size()), absent = scaled + 1;
  s.image_sizes.push_back(s.image_sizes[size_t(b.normal.image)]);
  s.image_sizes.push_back(s.image_sizes[size_t(b.normal.image)]);
  for (Material& m : s.materials) {
    m.emissive_texture = b.normal;
    m.emissive_texture.image = scaled;
    m.emissive_texture.uv_transform = glm::mat3(glm::vec3(4, 0, 0), glm::vec3(0, 4, 0), glm::vec3(0, 0, 1));
    m.occlusion_texture = b.normal;
    m.occlusion_texture.image = absent;
    m.occlusion_texture.texcoord = 1;
  }
  for (const Mesh& mesh : s.meshes)
    for (const Primitive& p : mesh.primitives) ASSERT_TRUE(p.texcoords1.empty());
  const std::vector<int> levels = levelsFor(s);
  ASSERT_EQ(levels.size(), s.image_sizes.size());
  EXPECT_EQ(levels[size_t(b.normal.image)], b.bound);
  const auto [w, h] = s.image_sizes[size_t(b.normal.image)];
  int most = 0;
  while ((std::max(w, h) >> (most + 1)) >= 1) ++most;
  EXPECT_EQ(levels[size_t(scaled)], std::min(b.bound + 2, most));
  EXPECT_EQ(levels[size_t(absent)], 0);
}

TEST(Levels, LevelZeroWhereTheBoundDoesNotHold) {
  Scene scene = load(nullptr);
  // A sampler without mipmaps reads level 0 whatever the distance.
  for (Material& m : scene.materials) m.normal_texture.sampler.min_filter = 0x2601;  // GL_LINEAR
  const std::vector<int> levels = levelsFor(scene);
  for (int l : levels) EXPECT_EQ(l, 0);
  // Seen from inside the sphere (the eye at its centre): no depth bound.
  Scene inside = load(nullptr);
  CameraPose pose = poseOf(inside);
  pose.world = glm::dmat4(1.0);
  const CameraMatrices m = cameraMatrices(pose, kSize, kSize, true);
  for (int l : finestUsefulLevels(inside, {{m.view, m.proj, kSize, kSize}})) EXPECT_EQ(l, 0);
}

}  // namespace
}  // namespace gp
