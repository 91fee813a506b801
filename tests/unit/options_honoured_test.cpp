// Every option honoured or refused, in every headless front end (issue "One plan for what a
// scene needs", item 2): each option either changes the output or ends in the exit code that
// says why (cli.md), never exit 0 with the picture it would have made without it. The
// window's side is tests/window/tests.cmake (parity with render under each option, and
// the refusals).
#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "run_cli.h"
#include "test_files.h"

namespace {

namespace fs = std::filesystem;
using gp::test::runCli;

// A folder of its own per test (ctest runs them in parallel): the name without the
// characters a folder name should not have.
fs::path scratch(std::string name) {
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-') ch = '_';
  return gp::test::scratchDir("options-honoured", name);
}

// The worksheet sample (a sphere: the CPU reference draws it) rendered by `renderer` with
// `opts`; its bytes, or "" with a test failure when the render did not exit 0.
std::string renderBytes(const std::string& renderer, const std::string& opts, const std::string& name,
                        const std::string& scene = "samples/worksheet/worksheet.gltf") {
  const fs::path out = scratch(renderer + "-" + name) / "out.png";
  const gp::test::CliResult r = runCli("render " + gp::test::sourcePath(scene) + " --renderer " + renderer +
                                       " --size 48 --ssaa 1 " + opts + " -o " + out.string());
  EXPECT_EQ(r.code, 0) << opts << ": " << r.output;
  return gp::test::fileBytes(out);
}

struct Changing {
  const char* renderer;
  const char* option;  // changes the picture of the worksheet sample
};

class OptionChangesTheOutput : public ::testing::TestWithParam<Changing> {};

// The option makes another picture than the defaults: it is not dropped on the way.
TEST_P(OptionChangesTheOutput, InThisFrontEnd) {
  const Changing c = GetParam();
  const std::string plain = renderBytes(c.renderer, "", std::string("plain") + c.option);
  const std::string with = renderBytes(c.renderer, c.option, std::string("with") + c.option);
  ASSERT_FALSE(plain.empty());
  ASSERT_FALSE(with.empty());
  EXPECT_NE(plain, with) << c.renderer << " ignored " << c.option;
}

INSTANTIATE_TEST_SUITE_P(
    Options, OptionChangesTheOutput,
    ::testing::Values(Changing{"cpu", "--exposure 1"}, Changing{"cpu", "--exposure -2"},
                      Changing{"cpu", "--tonemap neutral"}, Changing{"cpu", "--env-rotate 90"},
                      Changing{"cpu", "--exposure 2 --tonemap neutral"}, Changing{"gl", "--exposure 1"},
                      Changing{"gl", "--tonemap neutral"}, Changing{"gl", "--env-rotate 90"},
                      Changing{"gl", "--msaa 4"}),
    [](const auto& info) {
      std::string n = std::string(info.param.renderer) + info.param.option;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// --tonemap clamp states the encode's own clamp: the same pixels as none, by design (cli.md),
// in both renderers, and over-exposed too.
TEST(OptionsHonoured, TonemapClampIsTheEncodesClamp) {
  for (const char* renderer : {"cpu", "gl"})
    EXPECT_EQ(renderBytes(renderer, "--exposure 2 --tonemap clamp", "clamp"),
              renderBytes(renderer, "--exposure 2", "clamp-none"))
        << renderer;
}

struct Refused {
  const char* args;  // after `render SCENE`
  int code;  // cli.md
  const char* message;  // names the option
};

class OptionIsRefused : public ::testing::TestWithParam<Refused> {};

TEST_P(OptionIsRefused, ByNameWithItsExitCode) {
  const Refused c = GetParam();
  const fs::path out = scratch(std::string("refused") + c.args) / "out.png";
  const gp::test::CliResult r =
      runCli("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " --size 16 " + c.args +
             " -o " + out.string());
  EXPECT_EQ(r.code, c.code) << c.args << ": " << r.output;
  EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << c.args;
}

INSTANTIATE_TEST_SUITE_P(
    Options, OptionIsRefused,
    ::testing::Values(
        Refused{"--renderer cpu --roughness", 5, "--roughness: the CPU reference renderer (--renderer cpu) does not model"},
        Refused{"--renderer cpu --msaa 4", 5, "--msaa: the CPU reference renderer (--renderer cpu) does not multisample"},
        Refused{"--renderer cpu --msaa 0", 5, "--msaa: the CPU reference renderer"},
        Refused{"--renderer cpu --backend osmesa", 5, "--backend: the CPU reference renderer (--renderer cpu) makes no GL context"},
        Refused{"--mask sphere", 1, "--mask is an option of compare, not of render"},
        Refused{"--spp 64", 1, "--spp is an option of --renderer cpu (environment samples per ray), not of the GL renderer"},
        Refused{"--renderer gl --spp 8", 1, "--spp is an option of --renderer cpu"},
        Refused{"--shading pbr --part 2", 1, "--shading pbr: Part 2 is unshaded"},
        Refused{"--shading phong", 1, "--shading phong: expected auto, worksheet or pbr"},
        Refused{"--renderer cpu --spp 0", 1, "--spp needs N"}),
    [](const auto& info) { return "case" + std::to_string(info.index); });

// info and thumbnail (the GL path) refuse --spp by name too.
TEST(OptionsHonoured, InfoAndThumbnailRefuseSpp) {
  const std::string scene = gp::test::sourcePath("samples/worksheet/worksheet.gltf");
  const gp::test::CliResult info = runCli("info " + scene + " --spp 16");
  EXPECT_EQ(info.code, 1) << info.output;
  EXPECT_NE(info.output.find("--spp is an option of --renderer cpu"), std::string::npos) << info.output;
  const fs::path d = scratch("thumbnail-spp");
  const gp::test::CliResult thumb = runCli("thumbnail -s 16 " + scene + " " + (d / "a.png").string() + " --spp 16");
  EXPECT_EQ(thumb.code, 1) << thumb.output;
  EXPECT_NE(thumb.output.find("--spp is an option of --renderer cpu"), std::string::npos) << thumb.output;
  EXPECT_FALSE(fs::exists(d / "a.png"));
}

// info loads with the options render loads with (options.h loadOptions): --env at
// --env-size, and --limit, which it once parsed and dropped.
TEST(OptionsHonoured, InfoLoadsWithEnvSizeAndLimits) {
  const std::string scene = gp::test::sourcePath("samples/worksheet/worksheet.gltf");
  const std::string env = gp::test::sourcePath("samples/hdr/sky.hdr");
  const gp::test::CliResult plain = runCli("info " + scene + " --env " + env);
  ASSERT_EQ(plain.code, 0) << plain.output;
  EXPECT_NE(plain.output.find("\"source\": \"" + env + "\""), std::string::npos) << plain.output;
  EXPECT_EQ(plain.output.find("\"face_size\": 32,"), std::string::npos) << plain.output;
  const gp::test::CliResult sized = runCli("info " + scene + " --env " + env + " --env-size 32");
  ASSERT_EQ(sized.code, 0) << sized.output;
  EXPECT_NE(sized.output.find("\"face_size\": 32,"), std::string::npos) << sized.output;
  const gp::test::CliResult limited = runCli("info " + scene + " --limit pixels=10");
  EXPECT_EQ(limited.code, 2) << limited.output;
  EXPECT_NE(limited.output.find("images[1]: image is 256x256 pixels, over the pixels limit of 10"), std::string::npos)
      << limited.output;
}

// thumbnail writes its OUTPUT argument; a -o beside it is refused, not dropped.
TEST(OptionsHonoured, ThumbnailRefusesDashO) {
  const fs::path d = scratch("thumbnail");
  const gp::test::CliResult r = runCli("thumbnail -s 16 " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") +
                                       " " + (d / "a.png").string() + " -o " + (d / "b.png").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("-o is for render"), std::string::npos) << r.output;
}

}  // namespace
