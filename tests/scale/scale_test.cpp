// Batches beyond one machine (docs/scale.md): --shard K/N splits a batch into shares that
// render each input once under the names one batch gives; --skip-unchanged re-renders only
// what changed; outputs are renamed into place, so that a killed render leaves the old file
// or the new one; report merge joins the shards' reports.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "cli/atomic_write.h"
#include "cli/report_merge.h"
#include "run_cli.h"
#include "shard.h"
#include "test_files.h"

namespace fs = std::filesystem;
using gp::test::fileBytes;
using gp::test::runCli;
using gp::test::scratchDir;

namespace {

const std::string kSphere = GP_SOURCE_DIR "/tests/data/builtin";
const std::string kWorksheet = GP_SOURCE_DIR "/samples/worksheet";

nlohmann::json readJson(const fs::path& p) {
  return nlohmann::json::parse(fileBytes(p), nullptr, false);
}

// The temporary files of ours left in `dir`.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  std::string host;
  int pid = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (gp::parseTemporaryName(e.path().filename().string(), &host, &pid)) out.push_back(e.path().string());
  return out;
}

// 50 scenes: 24 folders each with sphere.gltf (the same stem: sphere.png, sphere-2.png ...)
// and a scene of its own name, plus sphere-2.gltf, whose own name the suffixes must avoid,
// and one more.
fs::path fiftyScenes(const fs::path& d) {
  const fs::path in = d / "in";
  for (int i = 0; i < 24; ++i) {
    const fs::path f = in / ("d" + std::to_string(i));
    fs::create_directories(f);
    fs::copy_file(kSphere + "/sphere.bin", f / "sphere.bin");
    fs::copy_file(kSphere + "/sphere.gltf", f / "sphere.gltf");
    fs::copy_file(kSphere + "/sphere.gltf", f / ("own" + std::to_string(i) + ".gltf"));
  }
  fs::copy_file(kSphere + "/sphere.gltf", in / "d0" / "sphere-2.gltf");
  fs::copy_file(kSphere + "/sphere.gltf", in / "d1" / "last.gltf");
  return in;
}

// Output file name -> input, from a --report.
std::map<std::string, std::string> outputsOf(const nlohmann::json& report) {
  std::map<std::string, std::string> m;
  for (const auto& f : report["files"]) {
    EXPECT_EQ(f["status"], "ok") << f.dump();
    m[fs::path(f["output"].get<std::string>()).filename().string()] = f["input"];
  }
  return m;
}

TEST(Shard, ParsesKOfNAndRefusesTheRest) {
  gp::Shard s;
  EXPECT_EQ(gp::parseShard("2/7", &s), "");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 7);
  EXPECT_EQ(s.text(), "2/7");
  for (const char* bad : {"7/7", "-1/3", "1/0", "1", "a/3", "1/3x", "/3", "1/", "0/10000000"})
    EXPECT_NE(gp::parseShard(bad, &s), "") << bad;
  // On the command line: exit 1 with the reason.
  const fs::path d = scratchDir("scale", "shard-usage");
  auto r = runCli("render " + kSphere + "/sphere.gltf --shard 3/3 -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("--shard needs K/N"), std::string::npos) << r.output;
  // Only render takes them: thumbnail, info and compare refuse them by name.
  r = runCli("thumbnail -s 32 --shard 0/2 " + kSphere + "/sphere.gltf " + (d / "t.png").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("--shard is for render, not thumbnail"), std::string::npos) << r.output;
  r = runCli("info " + kSphere + "/sphere.gltf --skip-unchanged");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("--skip-unchanged is for render, not info"), std::string::npos) << r.output;
  // --skip-unchanged with --reference or --camera all: exit 1.
  EXPECT_EQ(runCli("render " + kSphere + "/sphere.gltf --skip-unchanged --reference " + kSphere + "/x.png -o " +
                   (d / "a.png").string())
                .code,
            1);
  EXPECT_EQ(runCli("render " + kSphere + "/sphere.gltf --skip-unchanged --camera all -o " + (d / "a.png").string())
                .code,
            1);
  EXPECT_TRUE(fs::is_empty(d));
}

// The share of an input depends on its relative path only: the same in every build and on
// every machine (FNV-1a), and adding files moves no other file.
TEST(Shard, StableHashOfTheRelativePath) {
  EXPECT_EQ(gp::stableHash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(gp::stableHash(""), 0xcbf29ce484222325ull);
  std::vector<std::string> keys;
  for (int i = 0; i < 200; ++i) keys.push_back("lib/" + std::to_string(i) + "/model.glb");
  const gp::Shard s{1, 5};
  const auto before = gp::shardIndices(keys, s);
  for (int i = 0; i < 50; ++i) keys.push_back("new/" + std::to_string(i) + ".gltf");
  const auto after = gp::shardIndices(keys, s);
  ASSERT_GE(after.size(), before.size());
  EXPECT_TRUE(std::equal(before.begin(), before.end(), after.begin()));
  // Every share has some: the hash spreads them.
  for (int k = 0; k < 5; ++k) EXPECT_GT(gp::shardIndices(keys, {k, 5}).size(), 20u);
}

// N shards together render exactly the inputs of one batch, each once, under the same names
// (the -2 suffixes of same-stem files too) and with the same bytes.
TEST(Shard, SharesCoverOneBatchExactlyOnce) {
  const fs::path d = scratchDir("scale", "shards");
  const fs::path in = fiftyScenes(d);
  auto r = runCli("render " + in.string() + " --size 8 --ssaa 1 -q --out-dir " + (d / "one").string() +
                  " --report " + (d / "one.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto one = outputsOf(readJson(d / "one.json"));
  ASSERT_EQ(one.size(), 50u);
  EXPECT_TRUE(one.count("sphere-24.png"));
  EXPECT_EQ(one.at("sphere-2.png"), (in / "d0" / "sphere-2.gltf").string());
  for (int n : {1, 3, 7}) {
    std::map<std::string, std::string> all;
    size_t total = 0;
    int nonempty = 0;
    for (int k = 0; k < n; ++k) {
      const std::string tag = std::to_string(k) + "of" + std::to_string(n);
      const fs::path out = d / ("out" + std::to_string(n));
      r = runCli("render " + in.string() + " --size 8 --ssaa 1 -q --out-dir " + out.string() + " --shard " +
                 std::to_string(k) + "/" + std::to_string(n) + " --report " + (d / (tag + ".json")).string());
      ASSERT_EQ(r.code, 0) << r.output;
      const nlohmann::json report = readJson(d / (tag + ".json"));
      EXPECT_EQ(report["summary"]["shard"], std::to_string(k) + "/" + std::to_string(n));
      const auto part = outputsOf(report);
      total += part.size();
      nonempty += part.empty() ? 0 : 1;
      all.insert(part.begin(), part.end());
    }
    EXPECT_EQ(total, 50u) << "N = " << n << ": an input rendered twice or not at all";
    EXPECT_EQ(all, one) << "N = " << n;
    EXPECT_EQ(nonempty, n) << "N = " << n;
    for (const auto& [name, input] : one)
      EXPECT_EQ(fileBytes(d / ("out" + std::to_string(n)) / name), fileBytes(d / "one" / name)) << name;
  }
}

struct Counts {
  int rendered = -1, skipped = -1, failed = -1;
  std::set<std::string> rendered_outputs;
};
Counts countsOf(const fs::path& report) {
  const nlohmann::json j = readJson(report);
  Counts c;
  if (!j.is_object()) return c;
  c.rendered = j["summary"]["rendered"];
  c.skipped = j["summary"]["skipped"];
  c.failed = j["summary"]["failed"];
  for (const auto& f : j["files"])
    if (f["status"] == "ok") c.rendered_outputs.insert(fs::path(f["output"].get<std::string>()).filename().string());
  return c;
}

// Two worksheet copies share a folder (and its images); a third one has its own folder, and
// the built-in sphere has no image.
fs::path manifestScenes(const fs::path& d) {
  const fs::path in = d / "in";
  fs::create_directories(in);
  fs::copy(kWorksheet, in / "shared");
  fs::copy_file(in / "shared" / "worksheet.gltf", in / "shared" / "second.gltf");
  fs::copy(kWorksheet, in / "own");
  fs::copy(kSphere, in / "plain");
  return in;
}

TEST(SkipUnchanged, RendersOnlyWhatChanged) {
  const fs::path d = scratchDir("scale", "skip");
  const fs::path in = manifestScenes(d);
  const fs::path out = d / "out", rep = d / "r.json";
  const std::string base = "render " + in.string() + " --size 16 --ssaa 1 -q --skip-unchanged --out-dir " +
                           out.string() + " --report " + rep.string();
  auto r = runCli(base);
  ASSERT_EQ(r.code, 0) << r.output;
  Counts c = countsOf(rep);
  EXPECT_EQ(c.rendered, 4);
  EXPECT_TRUE(fs::exists(out / ".gltf-preview-manifest.json"));
  const std::string first = fileBytes(out / "worksheet.png");
  // A second run renders nothing.
  r = runCli(base);
  ASSERT_EQ(r.code, 0) << r.output;
  c = countsOf(rep);
  EXPECT_EQ(c.rendered, 0);
  EXPECT_EQ(c.skipped, 4);
  EXPECT_EQ(c.failed, 0);
  // A touched (changed) image re-renders exactly the scenes that use it: the two in its folder.
  { std::ofstream(in / "shared" / "env_px.png", std::ios::app | std::ios::binary) << '\0'; }
  r = runCli(base);
  ASSERT_EQ(r.code, 0) << r.output;
  c = countsOf(rep);
  EXPECT_EQ(c.rendered, 2);
  EXPECT_EQ(c.skipped, 2);
  EXPECT_EQ(c.rendered_outputs, (std::set<std::string>{"second.png", "worksheet-2.png"}));
  // An output removed or changed since is rendered again.
  fs::remove(out / "sphere.png");
  { std::ofstream(out / "worksheet.png", std::ios::binary) << "not the render"; }
  r = runCli(base);
  ASSERT_EQ(r.code, 0) << r.output;
  c = countsOf(rep);
  EXPECT_EQ(c.rendered_outputs, (std::set<std::string>{"sphere.png", "worksheet.png"}));
  EXPECT_EQ(fileBytes(out / "worksheet.png"), first);
  // Another --size re-renders all.
  r = runCli("render " + in.string() + " --size 12 --ssaa 1 -q --skip-unchanged --out-dir " + out.string() +
             " --report " + rep.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(countsOf(rep).rendered, 4);
}

TEST(SkipUnchanged, CorruptManifestIsOneLineAndAFullRender) {
  const fs::path d = scratchDir("scale", "corrupt");
  const fs::path in = manifestScenes(d);
  const fs::path out = d / "out", rep = d / "r.json";
  const std::string base = "render " + in.string() + " --size 16 --ssaa 1 --skip-unchanged --out-dir " +
                           out.string() + " --report " + rep.string();
  ASSERT_EQ(runCli(base).code, 0);
  for (const std::string& bad : {std::string("{\"entries\": [1, 2"), std::string("[]"), std::string("\x89PNG\0\0", 6),
                                 std::string("{\"entries\": {\"worksheet.png\": 7, \"x\": {\"files\": null}}}")}) {
    { std::ofstream(out / ".gltf-preview-manifest.json", std::ios::binary) << bad; }
    const auto r = runCli(base, "", "2>&1");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find(".gltf-preview-manifest.json: the manifest "), std::string::npos) << r.output;
    const Counts c = countsOf(rep);
    // Only a manifest that parses to entries keeps any: here none is usable.
    EXPECT_EQ(c.rendered, 4) << bad;
    EXPECT_TRUE(readJson(out / ".gltf-preview-manifest.json").is_object());
  }
}

// Shards writing into one folder at the same time each keep a manifest of their own: no
// entry is lost, and the next run of any split, or of none, renders nothing.
TEST(SkipUnchanged, ConcurrentShardsLoseNoEntry) {
  const fs::path d = scratchDir("scale", "concurrent");
  const fs::path in = fiftyScenes(d);
  const fs::path out = d / "out";
  std::vector<pid_t> pids;
  for (int k = 0; k < 3; ++k) {
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string shard = std::to_string(k) + "/3";
      execl(GP_CLI, GP_CLI, "render", in.c_str(), "--size", "8", "--ssaa", "1", "-q", "--skip-unchanged",
            "--shard", shard.c_str(), "--out-dir", out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    pids.push_back(pid);
  }
  for (pid_t p : pids) {
    int status = 0;
    waitpid(p, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  size_t entries = 0;
  for (int k = 0; k < 3; ++k) {
    const nlohmann::json m = readJson(out / (".gltf-preview-manifest.shard-" + std::to_string(k) + "-of-3.json"));
    ASSERT_TRUE(m.is_object());
    entries += m["entries"].size();
  }
  EXPECT_EQ(entries, 50u);
  for (const char* split : {" --shard 1/3", ""}) {
    const auto r = runCli("render " + in.string() + " --size 8 --ssaa 1 -q --skip-unchanged --out-dir " +
                          out.string() + split + " --report " + (d / "r.json").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(countsOf(d / "r.json").rendered, 0) << split;
  }
}

// A render killed with SIGKILL in the middle of its PNG encode (the test build's hook) leaves
// the old image whole; the next run removes the partial temporary file and writes the new
// one. In a sandboxed worker the supervisor removes it at once.
TEST(Atomic, KilledDuringEncodeLeavesTheOldFile) {
  const fs::path d = scratchDir("scale", "killed");
  const std::string scene = kWorksheet + "/worksheet.gltf";
  const fs::path out = d / "w.png";
  ASSERT_EQ(runCli("render " + scene + " --size 48 -o " + out.string()).code, 0);
  const std::string old = fileBytes(out);
  ASSERT_GT(old.size(), 600u);
  // In-process: the whole process dies.
  auto r = runCli("render " + scene + " --size 40 -o " + out.string(), "GP_TEST_KILL_IN_ENCODE=300");
  EXPECT_EQ(r.code, 128 + SIGKILL) << r.output;
  EXPECT_EQ(fileBytes(out), old);
  const auto left = temporaries(d);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(fs::file_size(left[0]), 300u);  // a partial PNG, killed in its encode
  // The next run cleans it up and writes the new image.
  r = runCli("render " + scene + " --size 40 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(temporaries(d).empty());
  EXPECT_NE(fileBytes(out), old);
  EXPECT_EQ(fileBytes(out).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string second = fileBytes(out);
  // A sandboxed worker killed in its encode: exit 3, the old file, no temporary file.
  r = runCli("render " + scene + " --size 48 --sandbox on -o " + out.string(), "GP_TEST_KILL_IN_ENCODE=300");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("SIGKILL"), std::string::npos) << r.output;
  EXPECT_EQ(fileBytes(out), second);
  EXPECT_TRUE(temporaries(d).empty());
  // The same sandboxed render without the hook renames its output into place.
  r = runCli("render " + scene + " --size 48 --sandbox on -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(fileBytes(out), old);
  EXPECT_TRUE(temporaries(d).empty());
}

// A batch with -j 2 killed in one worker's encode: that file keeps its old picture, its
// temporary file goes at the next run, the others are whole.
TEST(Atomic, KilledBatchWorkerLeavesWholeFiles) {
  const fs::path d = scratchDir("scale", "killed-batch");
  const fs::path in = manifestScenes(d), out = d / "out";
  const std::string base = "render " + in.string() + " --size 32 --ssaa 1 -q -j 2 --out-dir " + out.string();
  ASSERT_EQ(runCli(base).code, 0);
  const std::string old = fileBytes(out / "second.png");
  auto r = runCli(base + " --size 24 --report " + (d / "r.json").string(),
                  "GP_TEST_KILL_IN_ENCODE=200 GP_TEST_MATCH=second");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(fileBytes(out / "second.png"), old);
  EXPECT_EQ(temporaries(out).size(), 1u);
  r = runCli(base);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(temporaries(out).empty());
}

TEST(Atomic, TemporaryNamesAndStaleOnes) {
  const fs::path d = scratchDir("scale", "stale");
  const gp::AtomicTarget t = gp::atomicTarget((d / "a.png").string());
  EXPECT_FALSE(t.direct());
  EXPECT_EQ(fs::path(t.write).parent_path(), d);
  EXPECT_EQ(fs::path(t.write).extension(), ".png");  // the format follows the extension
  std::string host;
  int pid = 0;
  ASSERT_TRUE(gp::parseTemporaryName(fs::path(t.write).filename().string(), &host, &pid));
  EXPECT_EQ(pid, int(getpid()));
  EXPECT_FALSE(gp::parseTemporaryName("a.png", &host, &pid));
  EXPECT_FALSE(gp::parseTemporaryName(".gltf-preview-tmp-x-12", &host, &pid));
  // A device is written as it is, never renamed over.
  EXPECT_TRUE(gp::atomicTarget("/dev/full").direct());
  // Ours, of a process that is gone: removed; of this live one, and of another host (new):
  // kept.
  const pid_t gone = fork();
  if (gone == 0) _exit(0);
  waitpid(gone, nullptr, 0);
  const fs::path dead = fs::path(gp::atomicTarget((d / "b.png").string(), int(gone)).write);
  std::ofstream(dead) << "partial";
  std::ofstream(t.write) << "mine";
  std::ofstream(d / ".gltf-preview-tmp-otherhost-1-c.png") << "theirs";
  std::ofstream(d / "keep.png") << "x";
  const auto removed = gp::removeStaleTemporaries(d.string());
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0], dead.string());
  EXPECT_TRUE(fs::exists(t.write));
  EXPECT_TRUE(fs::exists(d / ".gltf-preview-tmp-otherhost-1-c.png"));
  EXPECT_EQ(gp::removeStaleTemporaries(d.string(), -1.0).size(), 1u);  // an old foreign one goes
  EXPECT_TRUE(fs::exists(d / "keep.png"));
}

void writeReport(const fs::path& p, int code, const std::string& shard, int files, int failed) {
  nlohmann::json fl = nlohmann::json::array();
  for (int i = 0; i < files; ++i)
    fl.push_back({{"input", shard + "/" + std::to_string(i)}, {"status", i < failed ? "failed" : "ok"}, {"exit_code", i < failed ? code : 0}});
  std::ofstream(p) << nlohmann::json{{"files", fl},
                                     {"summary", {{"files", files}, {"exit_code", code}, {"shard", shard}, {"jobs", 1}, {"total_ms", 10.0}}}}
                          .dump();
}

TEST(ReportMerge, TotalsAndTheMostSevereCode) {
  const fs::path d = scratchDir("scale", "merge");
  // cli.md's order: 3, 6, 7, 2, 5, 4, 0.
  EXPECT_EQ(gp::worseExitCode(4, 6), 6);
  EXPECT_EQ(gp::worseExitCode(2, 7), 7);
  EXPECT_EQ(gp::worseExitCode(3, 6), 3);
  EXPECT_EQ(gp::worseExitCode(5, 4), 5);
  EXPECT_EQ(gp::worseExitCode(0, 4), 4);
  writeReport(d / "a.json", 4, "0/3", 3, 1);
  writeReport(d / "b.json", 0, "1/3", 2, 0);
  writeReport(d / "c.json", 2, "2/3", 4, 2);
  auto r = runCli("report merge " + (d / "a.json").string() + " " + (d / "b.json").string() + " " +
                  (d / "c.json").string() + " -o " + (d / "all.json").string());
  EXPECT_EQ(r.code, 0) << r.output;
  nlohmann::json all = readJson(d / "all.json");
  EXPECT_EQ(all["files"].size(), 9u);
  EXPECT_EQ(all["summary"]["files"], 9);
  EXPECT_EQ(all["summary"]["failed"], 3);
  EXPECT_EQ(all["summary"]["rendered"], 6);
  EXPECT_EQ(all["summary"]["exit_code"], 2);
  EXPECT_EQ(all["summary"]["shards"].size(), 3u);
  EXPECT_TRUE(temporaries(d).empty());
}

TEST(ReportMerge, MissingOrUnreadableShardIsNamedAndExit2) {
  const fs::path d = scratchDir("scale", "merge-missing");
  writeReport(d / "a.json", 0, "0/3", 2, 0);
  std::ofstream(d / "bad.json") << "{\"files\": [";
  auto r = runCli("report merge " + (d / "a.json").string() + " " + (d / "gone.json").string() + " " +
                  (d / "bad.json").string() + " -o " + (d / "all.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("gone.json: cannot read the shard report"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.json: the shard report is not valid JSON"), std::string::npos) << r.output;
  const nlohmann::json all = readJson(d / "all.json");
  EXPECT_EQ(all["summary"]["files"], 2);
  EXPECT_EQ(all["summary"]["missing"].size(), 2u);
  EXPECT_EQ(all["summary"]["exit_code"], 2);
  // Usage: no -o, no report, another subcommand.
  EXPECT_EQ(runCli("report merge " + (d / "a.json").string()).code, 1);
  EXPECT_EQ(runCli("report merge -o " + (d / "x.json").string()).code, 1);
  EXPECT_EQ(runCli("report split " + (d / "a.json").string()).code, 1);
}

}  // namespace
