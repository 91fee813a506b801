// --roughness with a light that carries its own prefiltered mips (specularImages rows 1..):
// the loader decodes them as the rough levels; a mip of the wrong size drops them with a
// warning, so that the tool prefilters instead.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "image/image.h"
#include "loader.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

// The orientation fixture with mips of `sizes`, each face a solid grey of level 40 * (mip + 1).
fs::path fixtureWithMips(const std::string& name, const std::vector<int>& sizes) {
  const fs::path d = fs::path(GP_BINARY_DIR) / "test-out" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path src = fs::path(GP_SOURCE_DIR) / "tests/data/orientation";
  for (const auto& e : fs::directory_iterator(src)) fs::copy(e.path(), d / e.path().filename());
  std::ifstream in(d / "orientation.gltf");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string rows = "[[0, 1, 2, 3, 4, 5]", images;
  int next = 6;
  for (size_t m = 0; m < sizes.size(); ++m) {
    rows += ", [";
    for (int f = 0; f < 6; ++f) {
      const std::string file = "mip" + std::to_string(m + 1) + "_" + std::to_string(f) + ".png";
      std::vector<uint8_t> px(size_t(sizes[m]) * size_t(sizes[m]) * 3, uint8_t(40 * (m + 2)));
      std::string err;
      EXPECT_TRUE(writeImage((d / file).string(), sizes[m], sizes[m], 3, px.data(), &err)) << err;
      rows += (f ? ", " : "") + std::to_string(next++);
      images += ", {\"uri\": \"" + file + "\", \"mimeType\": \"image/png\"}";
    }
    rows += "]";
  }
  rows += "]";
  const std::string from = "[[0, 1, 2, 3, 4, 5]]";
  s.replace(s.find(from), from.size(), rows);
  const std::string last_image = "\"uri\": \"env_nz.png\",\n      \"mimeType\": \"image/png\"\n    }";
  const auto at = s.find(last_image);
  EXPECT_NE(at, std::string::npos);
  s.insert(at + last_image.size(), images);
  std::ofstream(d / "orientation.gltf") << s;
  return d / "orientation.gltf";
}

Scene load(const fs::path& file, bool mips) {
  Scene scene;
  LoadOptions o;
  o.env_mips = mips;
  LoadError e;
  EXPECT_TRUE(loadScene(file.string(), o, &scene, &e)) << e.message;
  return scene;
}

TEST(EnvLightMips, TheLightsOwnMipsBecomeTheRoughLevels) {
  const fs::path file = fixtureWithMips("env_light_mips", {32, 16});
  const Scene scene = load(file, true);
  ASSERT_TRUE(scene.environment);
  const auto& levels = scene.environment->rough_levels;
  ASSERT_EQ(levels.size(), 3u);
  EXPECT_EQ(levels[0][0].width, 64);
  EXPECT_EQ(levels[1][3].width, 32);
  EXPECT_EQ(levels[2][5].width, 16);
  EXPECT_EQ(levels[2][5].pixels8[0], 120) << "row 2's faces, in their order";
  EXPECT_TRUE(levels[2][5].srgb);
  // Without --roughness they are not decoded at all.
  EXPECT_TRUE(load(file, false).environment->rough_levels.empty());
}

TEST(EnvLightMips, AMipOfTheWrongSizeFallsBackWithAWarning) {
  const fs::path file = fixtureWithMips("env_light_mips_bad", {32, 8});
  const Scene scene = load(file, true);
  ASSERT_TRUE(scene.environment);
  EXPECT_TRUE(scene.environment->rough_levels.empty());
  bool warned = false;
  for (const auto& w : scene.warnings)
    warned |= w.find("specularImages[2]") != std::string::npos && w.find("prefiltered instead") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace gp
