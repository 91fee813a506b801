#include "huge_pages.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>

namespace gp {
namespace {

constexpr const char* kTunable = "glibc.malloc.hugetlb";

bool sanitizedBuild() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

}  // namespace

std::optional<std::string> hugePageTunables() {
  if (env("GP_HUGE_PAGES") == "0" || sanitizedBuild()) return std::nullopt;
  // Valgrind preloads its malloc; a second start would also leave valgrind behind.
  if (env("LD_PRELOAD").find("vgpreload") != std::string::npos) return std::nullopt;
  const std::string tunables = env("GLIBC_TUNABLES");
  if (tunables.find(kTunable) != std::string::npos) return std::nullopt;
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  if (!std::getline(thp, mode) || mode.find("[never]") != std::string::npos) return std::nullopt;
  return (tunables.empty() ? "" : tunables + ":") + kTunable + "=1";
}

bool mallocOnHugePages() { return env("GLIBC_TUNABLES").find(std::string(kTunable) + "=1") != std::string::npos; }

void restartOnHugePages(char** argv) {
  const std::optional<std::string> tunables = hugePageTunables();
  if (!tunables) return;
  const std::string before = env("GLIBC_TUNABLES");
  const bool had = std::getenv("GLIBC_TUNABLES") != nullptr;
  if (setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Not started again: go on as before, with the environment as it was.
  if (had) setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
}

}  // namespace gp
