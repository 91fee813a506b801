// The command line: exit codes and messages of cli.md for the first level of bad input,
// and the --reference regression path.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "image/image.h"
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
  EXPECT_NE(r.output.find("worksheet.gltf: images[3]: not a PNG, JPEG, WebP, HDR or EXR image"), std::string::npos)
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
                gp::test::sourcePath("tests/baselines/worksheet_part3.png"))
                .code,
            0);
  EXPECT_FALSE(fs::exists(d / "out.diff.png"));
}

gp::Image readPng(const fs::path& p) {
  gp::Image img;
  std::string err;
  EXPECT_TRUE(gp::readImageFile(p.string(), &img, &err)) << err;
  return img;
}

// Covered area in pixels: the sum of alpha over a --background none render.
double coveredPixels(const gp::Image& img) {
  double sum = 0.0;
  for (size_t i = 3; i < img.pixels8.size(); i += size_t(img.channels)) sum += img.pixels8[i] / 255.0;
  return sum;
}

// A two-camera scene (the worksheet sphere, radius 1, seen along -Z from 3 and from 6 with
// the same 45-degree field of view): --camera all writes .cam0 and .cam1, and the sphere's
// area in each is what its camera gives, pi (tan(asin(1 / D)) / tan(fov / 2) * H / 2)^2.
TEST(Cli, CameraAllNamesEachCamera) {
  const fs::path d = copyWorksheet("camera-all");
  nlohmann::json g = nlohmann::json::parse(gp::test::fileBytes(d / "worksheet.gltf"));
  const double fov = 0.7853981634;
  g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", fov}, {"znear", 0.1}, {"zfar", 100.0}}}},
                  {{"type", "perspective"}, {"perspective", {{"yfov", fov}, {"znear", 0.1}, {"zfar", 100.0}}}}};
  g["nodes"] = {g["nodes"][0], {{"camera", 0}, {"translation", {0.0, 0.0, 3.0}}}, {{"camera", 1}, {"translation", {0.0, 0.0, 6.0}}}};
  g["scenes"][0]["nodes"] = {0, 1, 2};
  std::ofstream(d / "two.gltf") << g.dump();
  const int size = 128;
  const Result r = run("render " + (d / "two.gltf").string() + " --camera all --background none --size " +
                       std::to_string(size) + " -o " + (d / "w.png").string());
  EXPECT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(d / "w.cam0.png"));
  ASSERT_TRUE(fs::exists(d / "w.cam1.png"));
  EXPECT_FALSE(fs::exists(d / "w.png"));
  const double near_area = coveredPixels(readPng(d / "w.cam0.png"));
  const double far_area = coveredPixels(readPng(d / "w.cam1.png"));
  auto expected = [&](double dist) {
    const double r_px = std::tan(std::asin(1.0 / dist)) / std::tan(fov / 2.0) * size / 2.0;
    return 3.14159265358979 * r_px * r_px;
  };
  EXPECT_NEAR(near_area, expected(3.0), 0.02 * expected(3.0));
  EXPECT_NEAR(far_area, expected(6.0), 0.02 * expected(6.0));
  EXPECT_EQ(run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " --camera 4 -o " + (d / "x.png").string()).code, 2);
}

// Images that only an occlusion or a metallic-roughness texture uses are never decoded: the
// preview draws neither (counted by --timings; the render is the same).
TEST(Cli, UnusedOcclusionAndMetallicRoughnessImagesAreNotDecoded) {
  const fs::path d = copyWorksheet("unused-images");
  fs::copy(d / "normal_scales.png", d / "occlusion.png");
  fs::copy(d / "normal_scales.png", d / "metal_rough.png");
  nlohmann::json g = nlohmann::json::parse(gp::test::fileBytes(d / "worksheet.gltf"));
  const int image = int(g["images"].size()), texture = int(g["textures"].size());
  g["images"].push_back({{"uri", "occlusion.png"}});
  g["images"].push_back({{"uri", "metal_rough.png"}});
  g["textures"].push_back({{"source", image}});
  g["textures"].push_back({{"source", image + 1}});
  g["materials"][0]["occlusionTexture"] = {{"index", texture}};
  g["materials"][0]["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {{"index", texture + 1}};
  std::ofstream(d / "more.gltf") << g.dump();
  auto decoded = [&](const std::string& file, const std::string& png) {
    const Result r = run("render " + (d / file).string() + " --size 32 --timings -o " + (d / png).string());
    EXPECT_EQ(r.code, 0) << r.output;
    const size_t at = r.output.find("\"images_decoded\": ");
    return at == std::string::npos ? -1 : std::atoi(r.output.c_str() + at + 18);
  };
  EXPECT_EQ(decoded("worksheet.gltf", "a.png"), 7);  // the normal map and six faces
  EXPECT_EQ(decoded("more.gltf", "b.png"), 7);
  EXPECT_EQ(gp::test::fileBytes(d / "a.png"), gp::test::fileBytes(d / "b.png"));
}

// A reference or a compare image of another size is a mismatch (exit 4) that names both sizes.
TEST(Cli, SizeMismatchExits4) {
  const fs::path d = scratch("size-mismatch");
  const std::string scene = gp::test::sourcePath("samples/worksheet/worksheet.gltf");
  const std::string baseline = gp::test::sourcePath("tests/baselines/worksheet_part4.png");
  Result r = run("render " + scene + " --size 64 -o " + (d / "small.png").string() + " --reference " + baseline);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("64x64"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("512x512"), std::string::npos) << r.output;
  r = run("compare " + (d / "small.png").string() + " " + baseline);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("size 64x64 differs from " + baseline + " (512x512)"), std::string::npos) << r.output;
  // An unreadable reference stays an input error.
  std::ofstream(d / "junk.png") << "not a png";
  EXPECT_EQ(run("render " + scene + " --size 64 -o " + (d / "o.png").string() + " --reference " + (d / "junk.png").string()).code, 2);
  EXPECT_EQ(run("compare " + (d / "small.png").string() + " " + (d / "junk.png").string()).code, 2);
}

// The numbers of the one warning line: "renders at most WxH pixels with N samples; using
// --ssaa S --msaa M".
struct Lowered {
  int max_w = 0, max_h = 0, samples = 0, ssaa = 0, msaa = 0;
  int lines = 0;
};
Lowered loweredWarning(const std::string& text) {
  Lowered l;
  for (size_t at = text.find("renders at most"); at != std::string::npos; at = text.find("renders at most", at + 1)) {
    ++l.lines;
    std::sscanf(text.c_str() + at, "renders at most %dx%d pixels with %d samples; using --ssaa %d --msaa %d", &l.max_w,
                &l.max_h, &l.samples, &l.ssaa, &l.msaa);
  }
  return l;
}

// --ssaa beyond the context's largest framebuffer is lowered to what fits, with one warning;
// 16384 x 3 = 49152 is over every GL implementation's limit.
TEST(Cli, SupersamplingIsLoweredToTheContextLimit) {
  const fs::path d = scratch("ssaa-limit");
  const Result r = run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") +
                       " --size 16384x1 --ssaa 3 -o " + (d / "wide.png").string());
  EXPECT_EQ(r.code, 0) << r.output;
  const Lowered l = loweredWarning(r.output);
  EXPECT_EQ(l.lines, 1) << r.output;
  EXPECT_GE(l.max_w, 16384) << r.output;
  EXPECT_GE(l.ssaa, 1);
  EXPECT_LT(l.ssaa, 3);
  EXPECT_LE(16384 * l.ssaa, l.max_w) << r.output;
  EXPECT_EQ(l.msaa, 0);
  const gp::Image img = readPng(d / "wide.png");
  EXPECT_EQ(img.width, 16384);
  EXPECT_EQ(img.height, 1);
  // Within the limit nothing is said.
  const Result ok = run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " --size 64 --ssaa 3 -o " +
                        (d / "small.png").string());
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(loweredWarning(ok.output).lines, 0) << ok.output;
}

// --msaa beyond GL_MAX_SAMPLES is lowered to it (64 is over every implementation's).
TEST(Cli, SampleCountIsLoweredToTheContextLimit) {
  const fs::path d = scratch("msaa-limit");
  const Result r = run("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " --size 32 --msaa 64 -o " +
                       (d / "ms.png").string());
  EXPECT_EQ(r.code, 0) << r.output;
  const Lowered l = loweredWarning(r.output);
  EXPECT_EQ(l.lines, 1) << r.output;
  EXPECT_EQ(l.ssaa, 2);
  EXPECT_EQ(l.msaa, l.samples);
  EXPECT_LT(l.msaa, 64);
  EXPECT_EQ(readPng(d / "ms.png").width, 32);
}

// --background env asked for in Part 1 draws the environment there (the part's default is
// #000000): the background pixels of Part 1 are those of Part 2, on both renderers.
TEST(Cli, ExplicitEnvBackgroundInPart1) {
  const fs::path d = scratch("part1-env");
  const std::string scene = gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " --size 48 --ssaa 1";
  for (const std::string renderer : {"gl", "cpu"}) {
    const std::string base = " --renderer " + renderer + " -o " + (d / renderer).string();
    ASSERT_EQ(run("render " + scene + " --part 1" + base + "_default.png").code, 0);
    const Result r = run("render " + scene + " --part 1 --background env" + base + "_env.png");
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_EQ(run("render " + scene + " --part 2" + base + "_part2.png").code, 0);
    const gp::Image def = readPng(d / (renderer + "_default.png")), env = readPng(d / (renderer + "_env.png")),
                    part2 = readPng(d / (renderer + "_part2.png"));
    ASSERT_EQ(env.width, 48);
    // The top-left corner is background in every one of them.
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(def.pixels8[size_t(c)], 0) << renderer;
      EXPECT_EQ(env.pixels8[size_t(c)], part2.pixels8[size_t(c)]) << renderer << " channel " << c;
    }
    EXPECT_GT(env.pixels8[0] + env.pixels8[1] + env.pixels8[2], 30) << renderer << ": the environment is not black";
  }
}

}  // namespace
