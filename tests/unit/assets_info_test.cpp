// `gltf-preview info SCENE` (cli.md): the JSON on stdout, and the exit codes of render.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_cli.h"

namespace {

using Result = gp::test::CliResult;

// stdout only: the JSON.
Result info(const std::string& args) { return gp::test::runCli("info " + args, "", "2>/dev/null"); }

std::string asset(const std::string& name) { return std::string(GP_SOURCE_DIR) + "/tests/data/assets/" + name; }

nlohmann::json parse(const Result& r) {
  EXPECT_EQ(r.code, 0) << r.output;
  try {
    return nlohmann::json::parse(r.output);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n"
                  << r.output;
    return {};
  }
}

bool contains(const nlohmann::json& list, const std::string& s) {
  for (const auto& e : list)
    if (e.is_string() && e.get<std::string>().find(s) != std::string::npos) return true;
  return false;
}

TEST(AssetsInfo, CountsBoundsAndVariantsOfAStrip) {
  const nlohmann::json j = parse(info(asset("quad_modes.gltf") + " --scene 1 --part 3"));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["scene"], 1);
  EXPECT_EQ(j["counts"]["nodes"], 3);
  EXPECT_EQ(j["counts"]["meshes"], 1);
  EXPECT_EQ(j["counts"]["primitives"], 1);
  EXPECT_EQ(j["counts"]["triangles"], 2);
  EXPECT_EQ(j["counts"]["vertices"], 6);  // flat normals unweld the strip's 4 vertices
  EXPECT_EQ(j["counts"]["cameras"], 0);
  EXPECT_EQ(j["bounds"]["min"], nlohmann::json::array({-1.0, -1.0, 0.0}));
  EXPECT_EQ(j["bounds"]["max"], nlohmann::json::array({1.0, 1.0, 0.0}));
  ASSERT_EQ(j["primitives"].size(), 1u);
  const auto& p = j["primitives"][0];
  EXPECT_EQ(p["path"], "meshes[1].primitives[0]");
  EXPECT_EQ(p["tangent_frame"], "none");
  EXPECT_TRUE(contains(p["shader_defines"], "ENV_BUILTIN"));
  EXPECT_FALSE(contains(p["shader_defines"], "HAS_NORMAL_MAP"));
}

TEST(AssetsInfo, ImagesExtensionsAndMaterialVariants) {
  const nlohmann::json j = parse(info(asset("texture_transform.gltf")));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["counts"]["textures"], 1);
  EXPECT_EQ(j["counts"]["images"], 1);
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["images"][0]["width"], 2);
  EXPECT_EQ(j["images"][0]["height"], 2);
  EXPECT_TRUE(contains(j["extensions_used"], "KHR_texture_transform"));
  EXPECT_TRUE(contains(j["extensions_used"], "KHR_materials_unlit"));
  EXPECT_TRUE(contains(j["extensions_required"], "KHR_texture_transform"));
  EXPECT_EQ(j["counts"]["cameras"], 2);  // one per scene
  const auto& defines = j["primitives"][0]["shader_defines"];
  EXPECT_TRUE(contains(defines, "HAS_BASE_COLOR_MAP"));
  EXPECT_TRUE(contains(defines, "BASE_COLOR_UV_TRANSFORM"));
  EXPECT_TRUE(contains(defines, "UNLIT"));
}

TEST(AssetsInfo, TangentFrameOfANormalMappedPrimitive) {
  const nlohmann::json j = parse(info(std::string(GP_SOURCE_DIR) + "/samples/worksheet/worksheet.gltf"));
  ASSERT_TRUE(j.is_object());
  bool any_frame = false;
  for (const auto& p : j["primitives"])
    if (p["tangent_frame"] != "none") {
      any_frame = true;
      EXPECT_TRUE(contains(p["shader_defines"], "HAS_NORMAL_MAP"));
    }
  EXPECT_TRUE(any_frame);
  // --tangent-frame is honoured.
  const nlohmann::json uv = parse(info(std::string(GP_SOURCE_DIR) + "/samples/worksheet/worksheet.gltf --tangent-frame uv"));
  bool all_uv = true;
  for (const auto& p : uv["primitives"])
    if (p["tangent_frame"] != "none") all_uv = all_uv && p["tangent_frame"] == "uv";
  EXPECT_TRUE(all_uv);
}

TEST(AssetsInfo, WarningsAreListed) {
  const nlohmann::json j = parse(info(asset("points_lines.gltf")));
  ASSERT_TRUE(j.is_object());
  EXPECT_TRUE(contains(j["warnings"], "meshes[0].primitives[1].mode"));
  EXPECT_TRUE(contains(j["warnings"], "meshes[0].primitives[2].mode"));
  const nlohmann::json n = parse(info(asset("no_scenes.gltf")));
  EXPECT_TRUE(n["scene"].is_null());
  EXPECT_EQ(n["counts"]["mesh_instances"], 2);
  EXPECT_EQ(n["bounds"]["max"][0], 3.0);
}

TEST(AssetsInfo, ExitCodesAsRender) {
  EXPECT_EQ(info(asset("required_unknown.gltf")).code, 5);
  EXPECT_EQ(info(asset("does_not_exist.gltf")).code, 2);
  EXPECT_EQ(info("").code, 1);
  EXPECT_EQ(info(asset("quad_modes.gltf") + " --bogus").code, 1);
  // The refusal names the extension on stderr.
  const std::string err = gp::test::runCli("info " + asset("required_unknown.gltf"), "", "2>&1 >/dev/null").output;
  EXPECT_NE(err.find("EXT_mesh_gpu_instancing"), std::string::npos);
}

}  // namespace
