// `info` prints the plan the renderer follows: for every sample and test asset and a spread of
// options, the variants of `gltf-preview info` (each primitive's shader_defines and
// background_shader_defines) are exactly the keys that Renderer::setScene compiled for the
// same options, and the textures it lists (images[].texture: which images, in which format)
// exactly the ones the renderer uploaded, in the GL internal format each got
// (viewer/plan/plan.h computes both).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gl/gl.h"
#include "gl_support.h"
#include "loader.h"
#include "options.h"
#include "plan/environment_prep.h"
#include "render/renderer.h"
#include "run_cli.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

// Every scene of samples/ and of the test assets that are meant to render (not hostile/).
std::vector<std::string> scenes() {
  std::vector<std::string> out;
  for (const char* dir : {"samples", "tests/data/assets", "tests/data/NormalTangentMirrorTest", "tests/data/builtin",
                          "tests/data/orientation"})
    for (const auto& e : fs::recursive_directory_iterator(fs::path(GP_SOURCE_DIR) / dir)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".gltf" || ext == ".glb")) out.push_back(e.path().string());
    }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

// "ENV_CUBE HAS_NORMAL_MAP ..." of one variant, in the order of ShaderKey::defines().
std::string joined(const nlohmann::json& list) {
  std::string s;
  for (const auto& d : list) s += d.get<std::string>() + " ";
  return s;
}

std::string joined(const ShaderKey& key) {
  std::istringstream in(key.defines());
  std::string s;
  for (std::string line; std::getline(in, line);) s += line.substr(std::string("#define ").size()) + " ";
  return s;
}

// What a plan says of a scene: its variants, and the format of each image's texture.
struct Seen {
  std::set<std::string> variants;
  std::map<int, std::string> textures;
  bool operator==(const Seen&) const = default;
};

// The GL internal format of a texture by the plan's name for it (plan/plan.h).
std::string formatName(GLint internal) {
  switch (internal) {
    case GL_R8: return "R8";
    case GL_RG8: return "RG8";
    case GL_RGB8: return "RGB8";
    case GL_RGBA8: return "RGBA8";
    case GL_SRGB8: return "SRGB8";
    case GL_SRGB8_ALPHA8: return "SRGB8_ALPHA8";
    case GL_RGB16F: return "RGB16F";
    case GL_RGBA16F: return "RGBA16F";
    default: return "GL " + std::to_string(internal);
  }
}

// The plan `info` prints for `scene` with `args`; false when info refused the scene.
bool infoVariants(const std::string& scene, const std::string& args, Seen* seen) {
  const test::CliResult r = test::runCli("info " + scene + " " + args, "", "2>/dev/null");
  if (r.code != 0) return false;
  const auto j = nlohmann::json::parse(r.output);
  std::set<std::string>* out = &seen->variants;
  for (const auto& im : j.at("images"))
    // A packed map's texture is {"in_alpha_of": [...]}: no texture of its own, no format.
    if (!im.at("texture").is_null() && im.at("texture").contains("format"))
      seen->textures[im.at("index").get<int>()] = im.at("texture").at("format").get<std::string>();
  for (const auto& p : j.at("primitives")) out->insert(joined(p.at("shader_defines")));
  if (!j.contains("background_shader_defines")) {
    ADD_FAILURE() << scene << ": info prints no background_shader_defines";
    return true;
  }
  if (!j.at("background_shader_defines").is_null()) out->insert(joined(j.at("background_shader_defines")));
  return true;
}

// The variants the renderer compiles for `scene` with `args`, loaded and prefiltered as
// `render` does, and the textures it uploads; false when the load refused the scene.
bool compiledVariants(const std::string& scene, const std::string& args, Seen* seen) {
  std::set<std::string>* out = &seen->variants;
  std::vector<std::string> a = words(args);
  a.push_back(scene);
  Options o;
  EXPECT_EQ(parseOptions(a, &o, false), "");
  const RenderSettings rs = renderSettings(o);
  LoadOptions lo;
  lo.scene = o.scene;
  lo.env = o.env;
  lo.env_size = o.env_size;
  planLoad(rs, &lo);
  Scene s;
  LoadError le;
  if (!loadScene(scene, lo, &s, &le)) return false;
  // As every front end: the prefiltered levels, irradiance and BRDF table that the plan asks for.
  PrepareOptions po;
  po.cache_dir = std::string(GP_BINARY_DIR) + "/plan-variants-prefilter";
  PrepareInfo info;
  prepareEnvironment(&s, rs, po, &info);
  Renderer renderer;  // a fresh one: compiledKeys() lists every variant it ever compiled
  std::string err;
  EXPECT_TRUE(renderer.init(&err)) << err;
  EXPECT_TRUE(renderer.setScene(s, rs, &err)) << scene << ": " << err;
  for (const ShaderKey& k : renderer.compiledKeys()) out->insert(joined(k));
  for (size_t i = 0; i < s.images.size(); ++i) {
    const unsigned id = renderer.textureId(int(i));
    if (id == 0) continue;
    GLint internal = 0;
    glBindTexture(GL_TEXTURE_2D, id);
    glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_INTERNAL_FORMAT, &internal);
    seen->textures[int(i)] = formatName(internal);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  return true;
}

class PlanVariants : public ::testing::TestWithParam<const char*> {};

TEST_P(PlanVariants, InfoPrintsWhatTheRendererCompiles) {
  ASSERT_TRUE(test::ensureContext());
  const std::string args = GetParam();
  int compared = 0;
  size_t textures = 0;
  for (const std::string& scene : scenes()) {
    Seen printed, compiled;
    const bool info_ok = infoVariants(scene, args, &printed);
    const bool render_ok = compiledVariants(scene, args, &compiled);
    EXPECT_EQ(info_ok, render_ok) << scene << " " << args;
    if (!info_ok || !render_ok) continue;
    ++compared;
    EXPECT_EQ(printed.variants, compiled.variants) << scene << " " << args;
    EXPECT_EQ(printed.textures, compiled.textures) << scene << " " << args;
    textures += compiled.textures.size();
  }
  EXPECT_GE(compared, 15);
  if (args.find("--part 1") == std::string::npos && args.find("--part 2") == std::string::npos) {
    EXPECT_GE(textures, size_t(5)) << "textures compared";
  }
}

INSTANTIATE_TEST_SUITE_P(Options, PlanVariants,
                         ::testing::Values("", "--part 1", "--part 2", "--part 3", "--part 4 --tangent-frame worksheet",
                                           "--part 4 --tangent-frame uv", "--exposure 1 --tonemap neutral",
                                           "--tonemap clamp --background none", "--part 1 --background env",
                                           "--roughness", "--roughness --part 2 --exposure -1", "--env none",
                                           "--shading worksheet", "--shading pbr", "--shading pbr --part 3",
                                           "--shading pbr --env none", "--shading pbr --roughness --exposure 1"),
                         [](const auto& info) { return "options" + std::to_string(info.index); });

}  // namespace
}  // namespace gp
