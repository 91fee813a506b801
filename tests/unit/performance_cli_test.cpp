// The performance levers' observable outcomes (docs/performance.md), never their speed:
// Mesa's shader cache in a writable folder when the default is not, a batch sharing one
// --env decodes and uploads it once per worker and compiles each variant once, and the
// levels a picture cannot read are not decoded (the -v line and `info` agree).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "run_cli.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

size_t filesUnder(const fs::path& d) {
  size_t n = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) ++n;
  return n;
}

// XDG_CACHE_HOME on a folder that cannot be made (under /proc): Mesa's default and the
// project's cache are both unwritable, so the tool points Mesa at $XDG_RUNTIME_DIR's.
std::string unwritableCacheEnv(const fs::path& runtime) {
  return "env -u MESA_SHADER_CACHE_DIR -u MESA_GLSL_CACHE_DIR XDG_CACHE_HOME=/proc/gp-no-cache XDG_RUNTIME_DIR=" +
         runtime.string();
}

TEST(PerformanceCli, ShaderCacheGoesToAWritableFolderWhenTheDefaultIsNot) {
  const fs::path d = gp::test::scratchDir("performance-test", "shader-cache");
  const fs::path runtime = d / "run";
  fs::create_directories(runtime);
  const gp::test::CliResult r = gp::test::runCli(
      "render " GP_SOURCE_DIR "/samples/worksheet/worksheet.gltf --size 16 --ssaa 1 -o " + (d / "a.png").string(),
      unwritableCacheEnv(runtime));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("shader cache"), std::string::npos) << r.output;
  EXPECT_GT(filesUnder(runtime / "gltf-preview" / "mesa_shader_cache"), 0u);
}

TEST(PerformanceCli, SandboxedThumbnailerWritesTheShaderCacheItIsPointedAt) {
  const fs::path d = gp::test::scratchDir("performance-test", "shader-cache-thumbnail");
  const fs::path runtime = d / "run";
  fs::create_directories(runtime);
  const gp::test::CliResult r = gp::test::runCli(
      "thumbnail -s 16 " GP_SOURCE_DIR "/samples/worksheet/worksheet.gltf " + (d / "t.png").string(),
      unwritableCacheEnv(runtime));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("sandbox violation"), std::string::npos) << r.output;
  EXPECT_GT(filesUnder(runtime / "gltf-preview" / "mesa_shader_cache"), 0u);
}

// Three files sharing one --env: -j 1 decodes and uploads it for the first file only and
// compiles the shared variants once; -j 2 once per worker.
TEST(PerformanceCli, BatchDecodesAndUploadsASharedEnvironmentOncePerWorker) {
  const fs::path d = gp::test::scratchDir("performance-test", "shared-env");
  const fs::path src(GP_SOURCE_DIR);
  fs::create_directories(d / "in");
  for (const char* k : {"a", "b", "c"}) fs::copy(src / "samples/worksheet", d / "in" / k);
  for (int jobs : {1, 2}) {
    const fs::path report = d / ("report-" + std::to_string(jobs) + ".json");
    const gp::test::CliResult r = gp::test::runCli("render " + (d / "in").string() + " --env " +
                                                   (src / "samples/nissibeach").string() + " --size 16 --ssaa 1 -j " +
                                                   std::to_string(jobs) + " -q --report " + report.string() +
                                                   " --out-dir " + (d / "out").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(gp::test::fileBytes(report));
    ASSERT_EQ(j["files"].size(), 3u);
    std::map<int, int> decodes, uploads, variants;
    for (const auto& f : j["files"]) {
      const int w = f["worker"].get<int>();
      decodes[w] += f["environment_decodes"].get<int>();
      uploads[w] += f["environment_uploads"].get<int>();
      variants[w] += f["shader_variants_compiled"].get<int>();
    }
    ASSERT_EQ(decodes.size(), size_t(jobs));
    for (const auto& [w, n] : decodes) EXPECT_EQ(n, 1) << "worker " << w << ", -j " << jobs;
    for (const auto& [w, n] : uploads) EXPECT_EQ(n, 1) << "worker " << w << ", -j " << jobs;
    // The bump-mapped mirror and the background: two variants per worker, whatever its files.
    for (const auto& [w, n] : variants) EXPECT_EQ(n, 2) << "worker " << w << ", -j " << jobs;
  }
}

// A small picture of the worksheet cannot read the finest levels of its 512 x 256 normal
// map: it is decoded smaller, at the level `info` reports for the same options.
TEST(PerformanceCli, DecodesOnlyTheLevelsThePictureCanRead) {
  const fs::path d = gp::test::scratchDir("performance-test", "levels");
  const std::string scene = GP_SOURCE_DIR "/samples/worksheet/worksheet.gltf";
  const gp::test::CliResult r =
      gp::test::runCli("render " + scene + " --size 24 --ssaa 1 -v -o " + (d / "a.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(images\[(\d+)\]: decoded at (\d+)x(\d+), level (\d+) of 512x256)")))
      << r.output;
  const int image = std::stoi(m[1]), level = std::stoi(m[4]);
  EXPECT_GE(level, 1);
  EXPECT_EQ(std::stoi(m[2]), 512 >> level);
  EXPECT_EQ(std::stoi(m[3]), 256 >> level);
  const gp::test::CliResult info = gp::test::runCli("info " + scene + " --size 24 --ssaa 1", "", "2>/dev/null");
  ASSERT_EQ(info.code, 0) << info.output;
  const nlohmann::json j = nlohmann::json::parse(info.output);
  EXPECT_EQ(j["images"][size_t(image)]["level"], level);
  // At the default size every level may be read.
  const gp::test::CliResult full = gp::test::runCli("info " + scene, "", "2>/dev/null");
  ASSERT_EQ(full.code, 0);
  EXPECT_EQ(nlohmann::json::parse(full.output)["images"][size_t(image)]["level"], 0);
}

}  // namespace

namespace {

// A supervised render (thumbnail) prints its worker's stages with the worker's own total, and
// the supervisor's total apart, each object saying which process it is.
TEST(PerformanceCli, ThumbnailTimingsNameTheWorkerAndTheSupervisor) {
  const fs::path d = gp::test::scratchDir("performance-cli", "thumbnail-timings");
  const gp::test::CliResult r = gp::test::runCli("thumbnail -s 32 " +
                                                     gp::test::sourcePath("samples/worksheet/worksheet.gltf") + " " +
                                                     (d / "t.png").string() + " --timings",
                                                 "", "2>&1 >/dev/null");
  ASSERT_EQ(r.code, 0) << r.output;
  nlohmann::json worker, supervisor;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("{\"backend\"", 0) != 0) continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    (j["process"] == "worker" ? worker : supervisor) = j;
  }
  ASSERT_FALSE(worker.is_null()) << r.output;
  ASSERT_FALSE(supervisor.is_null()) << r.output;
  EXPECT_EQ(supervisor["process"], "supervisor");
  EXPECT_GT(worker["render"].get<double>(), 0.0);
  EXPECT_GT(worker["total"].get<double>(), worker["render"].get<double>());
  EXPECT_GE(supervisor["total"].get<double>(), worker["total"].get<double>());
  EXPECT_EQ(worker["gl_contexts"], 1);
}

}  // namespace
