// The second start on transparent huge pages (viewer/app/huge_pages.h, docs/performance.md):
// the tool runs with glibc.malloc.hugetlb=1 wherever the kernel offers transparent huge
// pages and nothing else owns malloc, keeps the user's own GLIBC_TUNABLES, and leaves the
// tunable alone when GP_HUGE_PAGES=0 or the user set it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "huge_pages.h"
#include "run_cli.h"
#include "test_files.h"

namespace {

using gp::test::runCli;

// What this machine and build allow, found apart from the code under test.
bool hugePagesExpected() {
#if defined(__SANITIZE_ADDRESS__)
  return false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return false;
#endif
#endif
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  return std::getline(thp, mode) && mode.find("[never]") == std::string::npos;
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

TEST(HugePages, TheUsersChoiceAndTheSwitchAreKept) {
  for (const char* env : {"GP_HUGE_PAGES=0", "GLIBC_TUNABLES=glibc.malloc.hugetlb=0"}) {
    const std::string out = timingsOf(env);
    EXPECT_NE(out.find("\"malloc_huge_pages\": false"), std::string::npos) << env << ": " << out;
  }
}

TEST(HugePages, OtherTunablesStayAndTheTunableIsNotAddedTwice) {
  setenv("GLIBC_TUNABLES", "glibc.malloc.tcache_count=7", 1);
  unsetenv("GP_HUGE_PAGES");
  const auto t = gp::hugePageTunables();
  if (hugePagesExpected()) {
    ASSERT_TRUE(t.has_value());
    EXPECT_EQ(*t, "glibc.malloc.tcache_count=7:glibc.malloc.hugetlb=1");
  } else {
    EXPECT_FALSE(t.has_value());
  }
  setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
  EXPECT_FALSE(gp::hugePageTunables().has_value());
  EXPECT_TRUE(gp::mallocOnHugePages());
  unsetenv("GLIBC_TUNABLES");
  setenv("GP_HUGE_PAGES", "0", 1);
  EXPECT_FALSE(gp::hugePageTunables().has_value());
  EXPECT_FALSE(gp::mallocOnHugePages());
  unsetenv("GP_HUGE_PAGES");
}

}  // namespace
