// The second start with glibc's malloc tuned (viewer/app/malloc_tunables.h,
// docs/performance.md): the tool runs with glibc.malloc.hugetlb=1 wherever the kernel offers
// transparent huge pages, the host takes no freed memory back and nothing else owns malloc, and with the heap's mmap and trim
// thresholds and one arena; it keeps the user's own GLIBC_TUNABLES (a tunable the user named
// is not added again) and leaves malloc alone when GP_MALLOC_TUNABLES=0.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "malloc_tunables.h"
#include "run_cli.h"
#include "test_files.h"

namespace {

using gp::test::runCli;

bool sanitized() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#endif
#endif
  return false;
}

// What this machine and build allow: the kernel's THP mode found apart from the code under
// test; the host's free page reporting by freePageReporting, whose rule the fixtures of
// FreePageReporting below pin.
bool hugePagesExpected() {
  if (sanitized()) return false;
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  return std::getline(thp, mode) && mode.find("[never]") == std::string::npos &&
         !gp::freePageReporting(gp::kVirtioDevices);
}

std::string timingsOf(const std::string& env) {
  const auto dir = gp::test::scratchDir("huge-pages", env.empty() ? "plain" : std::to_string(env.size()));
  const gp::test::CliResult r = runCli("render " + gp::test::sourcePath("samples/worksheet/worksheet.gltf") +
                                           " --size 24 --ssaa 1 --timings -o " + (dir / "a.png").string(),
                                       env);
  EXPECT_EQ(r.code, 0) << r.output;
  return r.output;
}

TEST(HugePages, TheToolRunsOnThemWhereTheKernelOffersThem) {
  const std::string expected = std::string("\"malloc_huge_pages\": ") + (hugePagesExpected() ? "true" : "false");
  const std::string out = timingsOf("");
  EXPECT_NE(out.find(expected), std::string::npos) << out;
}

TEST(HugePages, TimingsSayWhetherTheHostTakesFreedMemoryBack) {
  const std::string expected =
      std::string("\"free_page_reporting\": ") + (gp::freePageReporting(gp::kVirtioDevices) ? "true" : "false");
  const std::string out = timingsOf("");
  EXPECT_NE(out.find(expected), std::string::npos) << out;
}

TEST(HugePages, TheUsersChoiceAndTheSwitchAreKept) {
  for (const char* env : {"GP_MALLOC_TUNABLES=0", "GLIBC_TUNABLES=glibc.malloc.hugetlb=0"}) {
    const std::string out = timingsOf(env);
    EXPECT_NE(out.find("\"malloc_huge_pages\": false"), std::string::npos) << env << ": " << out;
  }
}

constexpr const char* kAdded =
    "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=1073741824:glibc.malloc.arena_max=1";

TEST(HugePages, OtherTunablesStayAndTheTunableIsNotAddedTwice) {
  setenv("GLIBC_TUNABLES", "glibc.malloc.tcache_count=7", 1);
  unsetenv("GP_MALLOC_TUNABLES");
  const auto t = gp::mallocTunables();
  if (sanitized()) {  // the sanitizer owns malloc: nothing is added
    EXPECT_FALSE(t.has_value());
    unsetenv("GLIBC_TUNABLES");
    return;
  }
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(*t, std::string("glibc.malloc.tcache_count=7:") + (hugePagesExpected() ? "glibc.malloc.hugetlb=1:" : "") + kAdded);
  // The second start finds every tunable named: no third.
  setenv("GLIBC_TUNABLES", t->c_str(), 1);
  EXPECT_FALSE(gp::mallocTunables().has_value());
  EXPECT_EQ(gp::mallocOnHugePages(), hugePagesExpected());
  // A tunable the user set keeps the user's value; the others are added.
  setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=0:glibc.malloc.arena_max=4", 1);
  const auto u = gp::mallocTunables();
  ASSERT_TRUE(u.has_value());
  EXPECT_EQ(*u,
            "glibc.malloc.hugetlb=0:glibc.malloc.arena_max=4:glibc.malloc.mmap_threshold=33554432:"
            "glibc.malloc.trim_threshold=1073741824");
  EXPECT_FALSE(gp::mallocOnHugePages());
  unsetenv("GLIBC_TUNABLES");
  setenv("GP_MALLOC_TUNABLES", "0", 1);
  EXPECT_FALSE(gp::mallocTunables().has_value());
  EXPECT_FALSE(gp::mallocOnHugePages());
  unsetenv("GP_MALLOC_TUNABLES");
}

// What the second start set is what the process runs with (--timings' malloc_tunables): the
// added tunables, and a tunable the user named with the user's value.
TEST(HugePages, TheRestartedProcessHasTheTunables) {
  const std::string out = timingsOf("GLIBC_TUNABLES=glibc.malloc.arena_max=2");
  if (sanitized()) {
    EXPECT_NE(out.find("\"malloc_tunables\": \"glibc.malloc.arena_max=2\""), std::string::npos) << out;
    return;
  }
  EXPECT_NE(out.find(std::string("\"malloc_tunables\": \"glibc.malloc.arena_max=2:") +
                     (hugePagesExpected() ? "glibc.malloc.hugetlb=1:" : "") +
                     "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=1073741824\""),
            std::string::npos)
      << out;
}

// A fake /sys/bus/virtio/devices: one device folder per entry, with its device id, the
// features its driver took (sysfs writes them as a string of bits, bit 0 first) and, when
// bound, a driver entry.
struct FakeDevice {
  const char* id;
  const char* features;
  bool bound;
};
std::string fakeVirtio(const std::string& name, std::initializer_list<FakeDevice> devices) {
  const auto dir = gp::test::scratchDir("virtio", name);
  std::filesystem::remove_all(dir);
  int k = 0;
  for (const FakeDevice& d : devices) {
    const auto dev = dir / ("virtio" + std::to_string(k++));
    std::filesystem::create_directories(dev);
    std::ofstream(dev / "device") << d.id << "\n";
    std::ofstream(dev / "features") << d.features << "\n";
    if (d.bound) std::filesystem::create_directories(dev / "driver");
  }
  return dir.string();
}

// Bit 5 (VIRTIO_BALLOON_F_REPORTING) set, with bits 1 and 2 besides, as this project's
// machines show it.
constexpr const char* kReporting = "0110010100000000000000000000000010000000";
constexpr const char* kNoReporting = "0110000100000000000000000000000010000000";

TEST(FreePageReporting, ABoundBalloonThatReportsIsFound) {
  EXPECT_TRUE(gp::freePageReporting(
      fakeVirtio("reporting", {{"0x0002", kNoReporting, true}, {"0x0005", kReporting, true}})));
}

TEST(FreePageReporting, NoReportingBitNoDriverOrAnotherDeviceIsNot) {
  EXPECT_FALSE(gp::freePageReporting(fakeVirtio("no-bit", {{"0x0005", kNoReporting, true}})));
  EXPECT_FALSE(gp::freePageReporting(fakeVirtio("unbound", {{"0x0005", kReporting, false}})));
  // Bit 5 of a network or block device means something else.
  EXPECT_FALSE(gp::freePageReporting(fakeVirtio("other", {{"0x0001", kReporting, true}, {"0x0002", kReporting, true}})));
  EXPECT_FALSE(gp::freePageReporting(fakeVirtio("short", {{"0x0005", "01100", true}})));
  EXPECT_FALSE(gp::freePageReporting(fakeVirtio("none", {})));
  EXPECT_FALSE(gp::freePageReporting(gp::test::scratchDir("virtio", "missing").string() + "/absent"));
}

}  // namespace

namespace {

// The prefault module's choice (malloc_tunables.h prefaultAudit): the module beside the build,
// or another named by GP_PREFAULT_MODULE; nothing with GP_PREFAULT=0, with the user's own
// LD_AUDIT, or in a sanitized build.
TEST(Prefault, TheModuleIsNamedUnlessSwitchedOffOrTheUserAuditsAlready) {
  unsetenv("GP_PREFAULT");
  unsetenv("LD_AUDIT");
  unsetenv("GP_PREFAULT_MODULE");
  const auto found = gp::prefaultAudit();
  if (sanitized()) {
    EXPECT_FALSE(found.has_value());
    return;
  }
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(*found, std::string(GP_BINARY_DIR) + "/viewer/gltf-preview-prefault.so");
  const auto other = gp::test::scratchDir("prefault", "other") / "gltf-preview-prefault.so";
  std::ofstream(other) << "";
  setenv("GP_PREFAULT_MODULE", other.c_str(), 1);
  EXPECT_EQ(gp::prefaultAudit().value_or(""), other.string());
  setenv("GP_PREFAULT_MODULE", "/nonexistent/gltf-preview-prefault.so", 1);
  EXPECT_EQ(gp::prefaultAudit().value_or(""), *found) << "a missing override falls back to the usual places";
  unsetenv("GP_PREFAULT_MODULE");
  setenv("GP_PREFAULT", "0", 1);
  EXPECT_FALSE(gp::prefaultAudit().has_value());
  unsetenv("GP_PREFAULT");
  setenv("LD_AUDIT", "/usr/lib/someone-elses-audit.so", 1);
  EXPECT_FALSE(gp::prefaultAudit().has_value());
  EXPECT_FALSE(gp::prefaultInUse());
  setenv("LD_AUDIT", found->c_str(), 1);
  EXPECT_TRUE(gp::prefaultInUse());
  unsetenv("LD_AUDIT");
}

}  // namespace
