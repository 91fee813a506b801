// --shading and --spp as the parser and renderSettings read them (docs/pbr.md): an explicit
// --part means the worksheet path, pbr shades Parts 3 and 4 only, --spp reaches the settings.
#include <gtest/gtest.h>

#include "options.h"

namespace {

gp::RenderSettings settingsOf(const std::vector<std::string>& args, std::string* error = nullptr) {
  gp::Options o;
  const std::string e = gp::parseOptions(args, &o, false);
  if (error) *error = e;
  else EXPECT_EQ(e, "");
  return gp::renderSettings(o);
}

TEST(ShadingOptions, DefaultIsAuto) {
  EXPECT_EQ(settingsOf({"a.gltf"}).shading, gp::Shading::Auto);
  EXPECT_EQ(settingsOf({"a.gltf"}).spp, 0);
}

TEST(ShadingOptions, ParsedByName) {
  EXPECT_EQ(settingsOf({"a.gltf", "--shading", "worksheet"}).shading, gp::Shading::Worksheet);
  EXPECT_EQ(settingsOf({"a.gltf", "--shading", "pbr"}).shading, gp::Shading::Pbr);
  EXPECT_EQ(settingsOf({"a.gltf", "--shading", "auto"}).shading, gp::Shading::Auto);
}

TEST(ShadingOptions, ExplicitPartMeansWorksheet) {
  // Even --part 4, the default part: given explicitly, it asks for the worksheet's part.
  EXPECT_EQ(settingsOf({"a.gltf", "--part", "4"}).shading, gp::Shading::Worksheet);
  EXPECT_EQ(settingsOf({"a.gltf", "--part", "3", "--shading", "auto"}).shading, gp::Shading::Worksheet);
  // pbr asked for by name keeps pbr; the part then says whether normal maps are read.
  const gp::RenderSettings s = settingsOf({"a.gltf", "--part", "3", "--shading", "pbr"});
  EXPECT_EQ(s.shading, gp::Shading::Pbr);
  EXPECT_EQ(s.part, 3);
}

TEST(ShadingOptions, PbrRefusesTheUnshadedParts) {
  for (const char* part : {"1", "2"}) {
    std::string e;
    settingsOf({"a.gltf", "--shading", "pbr", "--part", part}, &e);
    EXPECT_NE(e.find("--shading pbr: Part"), std::string::npos) << e;
  }
}

TEST(ShadingOptions, BadValues) {
  std::string e;
  settingsOf({"a.gltf", "--shading", "phong"}, &e);
  EXPECT_EQ(e, "--shading phong: expected auto, worksheet or pbr");
  settingsOf({"a.gltf", "--shading"}, &e);
  EXPECT_EQ(e, "--shading needs auto, worksheet or pbr");
  for (const char* n : {"0", "-3", "x", "2000000"}) {
    settingsOf({"a.gltf", "--spp", n}, &e);
    EXPECT_NE(e.find("--spp needs N"), std::string::npos) << n;
  }
}

TEST(ShadingOptions, SppReachesTheSettings) { EXPECT_EQ(settingsOf({"a.gltf", "--spp", "256"}).spp, 256); }

}  // namespace
