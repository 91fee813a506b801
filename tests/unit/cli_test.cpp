// The command line: exit codes and messages of cli.md for the first level of bad input,
// and the --reference regression path.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "run_cli.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

using Result = gp::test::CliResult;
Result run(const std::string& args) { return gp::test::runCli(args); }

fs::path scratch(const std::string& name) { return gp::test::scratchDir("cli-test", name); }

// Copies the worksheet sample into a scratch folder so that tests can break it.
fs::path copyWorksheet(const std::string& name) {
  const fs::path d = scratch(name);
  for (const auto& e : fs::directory_iterator(gp::test::sourcePath("samples/worksheet"))) fs::copy(e.path(), d / e.path().filename());
  return d;
}

void replaceInFile(const fs::path& f, const std::string& from, const std::string& to) {
  std::ifstream in(f);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  std::ofstream(f) << s;
}

TEST(Cli, HelpAndVersion) {
  const Result h = run("--help");
  EXPECT_EQ(h.code, 0);
  for (const char* opt : {"--size", "--scene", "--camera", "--part", "--env", "--background", "--reference",
                          "--tolerance", "--tangent-frame", "--msaa", "--ssaa", "--timings"})
    EXPECT_NE(h.output.find(opt), std::string::npos) << opt;
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.output.rfind("gltf-preview ", 0), 0u);
}

TEST(Cli, UsageErrorsExit1) {
  EXPECT_EQ(run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " -o x.png --part 5").code, 1);
  EXPECT_EQ(run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " -o x.png --bogus").code, 1);
  EXPECT_EQ(run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " -o x.png --size 0x3").code, 1);
  EXPECT_EQ(run("frobnicate").code, 1);
}

TEST(Cli, MissingFile) {
  const Result r = run("render /nonexistent/scene.gltf -o " + (scratch("missing") / "o.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "/nonexistent/scene.gltf: no such file\n");
}

TEST(Cli, NotGltf) {
  const fs::path d = scratch("notgltf");
  std::ofstream(d / "junk.gltf") << "this is not json";
  const Result r = run("render " + (d / "junk.gltf").string() + " -o " + (d / "o.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, (d / "junk.gltf").string() + ": not a glTF file (neither JSON nor GLB)\n");
}

TEST(Cli, MissingImage) {
  const fs::path d = copyWorksheet("missing-image");
  fs::remove(d / "normal_scales.png");
  const Result r = run("render " + (d / "worksheet.gltf").string() + " -o " + (d / "o.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("worksheet.gltf: images[0].uri: cannot read image file 'normal_scales.png'"),
            std::string::npos)
      << r.output;
  // Part 3 does not read the normal map, so the same file renders.
  EXPECT_EQ(run("render " + (d / "worksheet.gltf").string() + " --part 3 -o " + (d / "o.png").string()).code, 0);
}

TEST(Cli, UndecodableImage) {
  const fs::path d = copyWorksheet("bad-image");
  std::ofstream(d / "env_py.png") << "not a png";
  const Result r = run("render " + (d / "worksheet.gltf").string() + " -o " + (d / "o.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("worksheet.gltf: images[3]: not a PNG, JPEG, HDR or EXR image"), std::string::npos)
      << r.output;
}

TEST(Cli, MalformedEnvironment) {
  const fs::path d = copyWorksheet("bad-env");
  replaceInFile(d / "worksheet.gltf", "\"specularImageSize\": 256", "\"specularImageSize\": 128");
  Result r = run("render " + (d / "worksheet.gltf").string() + " -o " + (d / "o.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("images[1]: face is 256x256, specularImageSize says 128"), std::string::npos) << r.output;
  replaceInFile(d / "worksheet.gltf", "\"light\": 0", "\"light\": 3");
  r = run("render " + (d / "worksheet.gltf").string() + " -o " + (d / "o.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("scenes[0].extensions.EXT_lights_image_based.light: light index 3 is out of range"),
            std::string::npos)
      << r.output;
}

TEST(Cli, ReferenceMismatchWritesActualAndDiff) {
  const fs::path d = scratch("reference");
  const std::string scene = gp::test::sourcePath("samples/worksheet/worksheet.gltf");
  // Part 3 against the Part 4 baseline: the bumps differ on most of the sphere.
  const Result r = run("render " + scene + " --part 3 --ssaa 1 -o " + (d / "out.png").string() +
                       " --reference " + gp::test::sourcePath("tests/baselines/worksheet_part4.png"));
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_TRUE(fs::exists(d / "out.actual.png"));
  EXPECT_TRUE(fs::exists(d / "out.diff.png"));
  EXPECT_NE(r.output.find((d / "out.diff.png").string()), std::string::npos) << r.output;
  // The same render against its own baseline passes and writes no difference image.
  fs::remove(d / "out.diff.png");
  EXPECT_EQ(run("render " + scene + " --part 3 --ssaa 1 -o " + (d / "out.png").string() + " --reference " +
                gp::test::sourcePath("tests/baselines/worksheet_part3.png")).code, 0);
  EXPECT_FALSE(fs::exists(d / "out.diff.png"));
}

TEST(Cli, CameraAllNamesEachCamera) {
  const fs::path d = scratch("camera-all");
  const Result r = run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " --camera all --size 64 -o " +
                       (d / "w.png").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "w.cam0.png"));
  EXPECT_EQ(run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " --camera 4 -o " + (d / "x.png").string()).code, 2);
}

}  // namespace
