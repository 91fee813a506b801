// The environment and HDR options of the command line (docs/environments.md): defaults that
// keep the LDR path's bytes, usage and input errors, the prefilter stage timing and its cache.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "image/image.h"
#include "run_cli.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

using Result = gp::test::CliResult;
Result run(const std::string& args, const std::string& env = "") { return gp::test::runCli(args, env); }

fs::path scratch(const std::string& name) { return gp::test::scratchDir("cli-test", name); }

TEST(EnvCli, ExplicitDefaultsGiveIdenticalBytes) {
  const fs::path d = scratch("env_defaults");
  const std::string scene = gp::test::sourcePath("samples/worksheet/worksheet.gltf");
  ASSERT_EQ(run("render " + scene + " --size 128 -o " + (d / "a.png").string()).code, 0);
  const Result b = run("render " + scene + " --size 128 --exposure 0 --tonemap none --env-rotate 0 -o " +
                       (d / "b.png").string());
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(gp::test::fileBytes(d / "a.png"), gp::test::fileBytes(d / "b.png"));
  // And they do act: exposure changes the pixels.
  ASSERT_EQ(run("render " + scene + " --size 128 --exposure 1 -o " + (d / "c.png").string()).code, 0);
  EXPECT_NE(gp::test::fileBytes(d / "a.png"), gp::test::fileBytes(d / "c.png"));
}

TEST(EnvCli, BadValuesAreUsageErrors) {
  const std::string scene = gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " -o /dev/null";
  Result r = run("render " + scene + " --tonemap filmic");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("--tonemap filmic: expected none, clamp or neutral"), std::string::npos) << r.output;
  EXPECT_EQ(run("render " + scene + " --env-size 0").code, 1);
  EXPECT_EQ(run("render " + scene + " --exposure bright").code, 1);
  EXPECT_EQ(run("render " + scene + " --env-rotate").code, 1);
}

TEST(EnvCli, PanoramaInputErrors) {
  const std::string scene = gp::test::sourcePath("samples/worksheet/worksheet.gltf");
  Result r = run("render " + scene + " -o /dev/null --env " + gp::test::sourcePath("samples/worksheet/env_px.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("a panorama must be 2:1 equirectangular; this image is 256x256"), std::string::npos)
      << r.output;
  r = run("render " + scene + " -o /dev/null --env " + gp::test::sourcePath("samples/hdr/hdr.gltf"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("neither a folder of six cube faces nor a panorama"), std::string::npos) << r.output;
}

// --env-size sets the cube faces a panorama is resampled to (-v names them); without it a
// face is the panorama's width / 4.
TEST(EnvCli, PanoramaFaceSize) {
  const fs::path d = scratch("env_size");
  const std::string sky = gp::test::sourcePath("samples/hdr/sky.hdr");
  const std::string args = "render " + gp::test::sourcePath("samples/hdr/hdr.gltf") + " --env " + sky + " --size 64 -v -o ";
  Result r = run(args + (d / "a.png").string() + " --env-size 32");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("environment " + sky + ": cube faces 32x32\n"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(d / "a.png"));
  r = run(args + (d / "b.png").string() + " --env-size 48");
  EXPECT_NE(r.output.find("environment " + sky + ": cube faces 48x48\n"), std::string::npos) << r.output;
  EXPECT_NE(gp::test::fileBytes(d / "a.png"), gp::test::fileBytes(d / "b.png"));
  gp::ImageProbe probe;
  std::string err;
  const std::string bytes = gp::test::fileBytes(sky);
  ASSERT_TRUE(gp::probeImage(std::vector<uint8_t>(bytes.begin(), bytes.end()), sky, &probe, &err)) << err;
  r = run(args + (d / "c.png").string());
  EXPECT_NE(r.output.find("environment " + sky + ": cube faces " + std::to_string(probe.width / 4) + "x" +
                          std::to_string(probe.width / 4) + "\n"),
            std::string::npos)
      << r.output;
}

// --timings has a "prefilter" stage; the second run reads the cache (-v says so) and
// --no-cache neither reads nor writes it.
TEST(EnvCli, PrefilterTimingAndCache) {
  const fs::path d = scratch("env_cache");
  const std::string xdg = "XDG_CACHE_HOME=" + (d / "cache").string();
  const std::string args = "render " + gp::test::sourcePath("samples/rough/rough.gltf") + " --roughness --size 64 -v --timings -o " +
                           (d / "a.png").string();
  Result r = run(args, xdg);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"prefilter\": "), std::string::npos);
  EXPECT_EQ(r.output.find("\"prefilter\": 0,"), std::string::npos) << "the prefilter was timed";
  EXPECT_NE(r.output.find("computed, cached in " + (d / "cache" / "gltf-preview").string()), std::string::npos)
      << r.output;
  r = run(args, xdg);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("read from " + (d / "cache" / "gltf-preview").string()), std::string::npos) << r.output;
  const std::string cached = gp::test::fileBytes(d / "a.png");
  fs::remove_all(d / "cache");
  r = run(args + " --no-cache", xdg);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("computed, not cached"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "cache" / "gltf-preview"));  // (Mesa keeps its shader cache beside it)
  EXPECT_EQ(gp::test::fileBytes(d / "a.png"), cached) << "the cache returns what the prefilter computes";
  // An unwritable cache folder is no error.
  r = run(args, "XDG_CACHE_HOME=/dev/null");
  EXPECT_EQ(r.code, 0) << r.output;
}

}  // namespace
