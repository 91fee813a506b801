// Batch rendering: folders and list files as input, the batch keeps going past a broken
// file and exits with the worst code, --report records each file, and -j 2 renders the same
// pictures as one process.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "run_cli.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

int run(const std::string& args, std::string* output = nullptr) {
  const gp::test::CliResult r = gp::test::runCli(args);
  if (output) *output = r.output;
  return r.code;
}

// Each test its own folder: ctest runs them in parallel.
fs::path makeBatchFolder(const std::string& name) {
  const fs::path d = gp::test::scratchDir("batch-test", name);
  fs::create_directories(d / "in" / "sub");
  const fs::path src(GP_SOURCE_DIR);
  fs::copy(src / "samples/worksheet", d / "in" / "a_worksheet");
  fs::copy(src / "tests/data/builtin", d / "in" / "sub" / "c_builtin");
  std::ofstream(d / "in" / "b_broken.gltf") << "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [7]}]}";
  return d;
}

// The --timings object of a run's output.
nlohmann::json timingsOf(const std::string& out) {
  const size_t at = out.rfind("{\"backend\"");
  if (at == std::string::npos) return nlohmann::json::object();
  return nlohmann::json::parse(out.substr(at, out.find('\n', at) - at));
}

// A batch in one process makes one GL context and compiles each shader variant once: two
// copies of the worksheet and the built-in sphere compile what the worksheet and the sphere
// compile alone (counted by --timings, not timed).
TEST(Batch, ReusesTheContextAndCompiledVariants) {
  const fs::path d = makeBatchFolder("reuse");
  fs::remove(d / "in" / "b_broken.gltf");
  fs::copy(GP_SOURCE_DIR "/samples/worksheet", d / "in" / "sub" / "d_worksheet");
  std::string out;
  ASSERT_EQ(run("render " + (d / "in/a_worksheet/worksheet.gltf").string() + " --size 32 --timings -o " +
                    (d / "w.png").string(),
                &out),
            0)
      << out;
  const nlohmann::json one = timingsOf(out);
  ASSERT_EQ(run("render " + (d / "in/sub/c_builtin/sphere.gltf").string() + " --size 32 --timings -o " +
                    (d / "s.png").string(),
                &out),
            0)
      << out;
  const nlohmann::json other = timingsOf(out);
  EXPECT_EQ(one["gl_contexts"], 1);
  EXPECT_EQ(one["images_decoded"], 7);  // the normal map and six faces
  EXPECT_EQ(one["shader_variants"], 2);  // the bump-mapped mirror and the background
  EXPECT_EQ(other["images_decoded"], 0);
  ASSERT_EQ(run("render " + (d / "in").string() + " --size 32 --timings --out-dir " + (d / "o").string(), &out), 0)
      << out;
  const nlohmann::json batch = timingsOf(out);
  EXPECT_NE(out.find("3 files, 0 failed"), std::string::npos) << out;
  EXPECT_EQ(batch["gl_contexts"], 1) << out;
  EXPECT_EQ(batch["shader_variants"], one["shader_variants"].get<int>() + other["shader_variants"].get<int>()) << out;
  EXPECT_EQ(batch["images_decoded"], 2 * one["images_decoded"].get<int>()) << out;
}

TEST(Batch, FolderKeepsGoingPastABrokenFileAndReports) {
  const fs::path d = makeBatchFolder("folder");
  std::string out;
  const int code = run("render " + (d / "in").string() + " --size 48 --out-dir " + (d / "o1").string() +
                           " --report " + (d / "r1.json").string(),
                       &out);
  EXPECT_EQ(code, 2) << out;  // the worst failure: an input error
  EXPECT_NE(out.find("b_broken.gltf: scenes[0].nodes[0]"), std::string::npos) << out;
  EXPECT_NE(out.find("3 files, 1 failed"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(d / "o1" / "worksheet.png"));
  EXPECT_TRUE(fs::exists(d / "o1" / "sphere.png"));
  std::ifstream rf(d / "r1.json");
  const auto report = nlohmann::json::parse(rf);
  ASSERT_EQ(report["files"].size(), 3u);
  EXPECT_EQ(report["files"][0]["status"], "ok");
  EXPECT_EQ(report["files"][1]["exit_code"], 2);
  EXPECT_EQ(report["files"][2]["status"], "ok");
  EXPECT_EQ(report["summary"]["failed"], 1);
  EXPECT_EQ(report["summary"]["exit_code"], 2);
}

TEST(Batch, TwoWorkersRenderTheSamePictures) {
  const fs::path d = makeBatchFolder("workers");
  fs::remove(d / "in" / "b_broken.gltf");
  // A list file: one path per line, relative to the list, with a comment.
  std::ofstream(d / "scenes.list") << "# scenes\nin/a_worksheet/worksheet.gltf\n\nin/sub/c_builtin/sphere.gltf\n";
  ASSERT_EQ(run("render @" + (d / "scenes.list").string() + " --size 48 --out-dir " + (d / "one").string()), 0);
  std::string out;
  ASSERT_EQ(run("render " + (d / "scenes.list").string() + " --size 48 -j 2 --out-dir " + (d / "two").string() +
                    " --report " + (d / "r2.json").string(),
                &out),
            0)
      << out;
  for (const char* f : {"worksheet.png", "sphere.png"}) {
    ASSERT_TRUE(fs::exists(d / "two" / f)) << f;
    EXPECT_EQ(gp::test::fileBytes(d / "one" / f), gp::test::fileBytes(d / "two" / f)) << f;
  }
  std::ifstream rf(d / "r2.json");
  const auto report = nlohmann::json::parse(rf);
  EXPECT_EQ(report["summary"]["jobs"], 2);
  // Two files over two workers: each worker rendered one.
  EXPECT_NE(report["files"][0]["worker"], report["files"][1]["worker"]);
}

// Khronos-style folders: the same stem in two places. The first in input order keeps
// {stem}.png, the other writes {stem}-2.png with a warning (one process and two workers).
TEST(Batch, SameStemInputsGetDistinctOutputs) {
  const fs::path d = gp::test::scratchDir("batch-test", "same-stem");
  fs::create_directories(d / "in");
  const fs::path src(GP_SOURCE_DIR);
  fs::copy(src / "samples/worksheet", d / "in" / "glTF");
  fs::rename(d / "in" / "glTF" / "worksheet.gltf", d / "in" / "glTF" / "scene.gltf");
  fs::copy(src / "tests/data/builtin", d / "in" / "glTF-Other");
  fs::rename(d / "in" / "glTF-Other" / "sphere.gltf", d / "in" / "glTF-Other" / "scene.gltf");
  // A file whose own stem is scene-2: the second scene.gltf must not take its name.
  fs::create_directories(d / "in" / "z");
  fs::copy(src / "tests/data/builtin", d / "in" / "z" / "b");
  fs::rename(d / "in" / "z" / "b" / "sphere.gltf", d / "in" / "z" / "b" / "scene-2.gltf");
  for (const std::string jobs : {"1", "2"}) {
    const fs::path o = d / ("out" + jobs);
    std::string out;
    ASSERT_EQ(run("render " + (d / "in").string() + " --size 48 -j " + jobs + " --out-dir " + o.string() +
                      " --report " + (d / ("r" + jobs + ".json")).string(),
                  &out),
              0)
        << out;
    // Folders list in string order: glTF-Other/ before glTF/.
    EXPECT_NE(out.find((d / "in" / "glTF" / "scene.gltf").string() + ": " +
                       (d / "in" / "glTF-Other" / "scene.gltf").string() +
                       " writes scene.png too; this one writes scene-3.png"),
              std::string::npos)
        << out;
    ASSERT_TRUE(fs::exists(o / "scene.png"));
    ASSERT_TRUE(fs::exists(o / "scene-2.png"));
    ASSERT_TRUE(fs::exists(o / "scene-3.png"));
    // The worksheet (a cube environment) differs from the built-in sky; the two built-in
    // copies render the same picture.
    EXPECT_NE(gp::test::fileBytes(o / "scene.png"), gp::test::fileBytes(o / "scene-3.png"));
    EXPECT_EQ(gp::test::fileBytes(o / "scene.png"), gp::test::fileBytes(o / "scene-2.png"));
    std::ifstream rf(d / ("r" + jobs + ".json"));
    const auto report = nlohmann::json::parse(rf);
    ASSERT_EQ(report["files"].size(), 3u);
    EXPECT_EQ(report["files"][0]["output"], (o / "scene.png").string());
    EXPECT_EQ(report["files"][1]["output"], (o / "scene-3.png").string());
    EXPECT_EQ(report["files"][2]["output"], (o / "scene-2.png").string());
  }
}

}  // namespace
