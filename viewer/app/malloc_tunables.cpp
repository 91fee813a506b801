#include "malloc_tunables.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "module_open.h"

namespace gp {
namespace {

constexpr const char* kHugeTlb = "glibc.malloc.hugetlb";
// The tunables added besides hugetlb, with their values (malloc_tunables.h says why).
constexpr const char* kOthers[][2] = {{"glibc.malloc.mmap_threshold", "33554432"},
                                      {"glibc.malloc.trim_threshold", "1073741824"},
                                      {"glibc.malloc.arena_max", "1"}};

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

// Valgrind preloads its malloc; a second start would also leave valgrind behind.
bool underValgrind() { return env("LD_PRELOAD").find("vgpreload") != std::string::npos; }

constexpr const char* kPrefaultModule = "gltf-preview-prefault.so";

}  // namespace

bool freePageReporting(const std::string& virtio_devices) {
  std::error_code ec;
  // Stepped with error codes: a device that goes away during the scan ends it, not the process.
  for (std::filesystem::directory_iterator it(virtio_devices, ec), last; !ec && it != last; it.increment(ec)) {
    const std::filesystem::directory_entry& d = *it;
    std::ifstream device(d.path() / "device"), features(d.path() / "features");
    std::string id, bits;
    // Device 5 is the balloon; bit 5 of the features the driver took is VIRTIO_BALLOON_F_REPORTING.
    if (!(device >> id) || id != "0x0005" || !(features >> bits) || bits.size() <= 5 || bits[5] != '1') continue;
    if (std::filesystem::exists(d.path() / "driver", ec)) return true;
  }
  return false;
}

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

std::optional<std::string> prefaultAudit() {
  if (env("GP_PREFAULT") == "0" || std::getenv("LD_AUDIT") || sanitizedBuild() || underValgrind())
    return std::nullopt;
  for (const std::string& c : detail::moduleCandidates(kPrefaultModule, "GP_PREFAULT_MODULE"))
    if (access(c.c_str(), R_OK) == 0) return c;
  return std::nullopt;
}

bool prefaultInUse() { return env("LD_AUDIT").find(kPrefaultModule) != std::string::npos; }

std::optional<std::string> mallocTunables() {
  if (env("GP_MALLOC_TUNABLES") == "0" || sanitizedBuild() || underValgrind()) return std::nullopt;
  std::string tunables = env("GLIBC_TUNABLES");
  bool added = false;
  auto add = [&](const std::string& name, const std::string& value) {
    if (tunables.find(name + "=") != std::string::npos) return;
    tunables += (tunables.empty() ? "" : ":") + name + "=" + value;
    added = true;
  };
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  if (std::getline(thp, mode) && mode.find("[never]") == std::string::npos &&
      !freePageReporting(kVirtioDevices))
    add(kHugeTlb, "1");
  for (const auto& t : kOthers) add(t[0], t[1]);
  if (!added) return std::nullopt;
  return tunables;
}

bool mallocOnHugePages() { return env("GLIBC_TUNABLES").find(std::string(kHugeTlb) + "=1") != std::string::npos; }

std::string mallocTunablesInUse() { return env("GLIBC_TUNABLES"); }

bool setRestartEnvironment() {
  const std::optional<std::string> tunables = mallocTunables();
  if (!tunables || setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return false;
  if (const std::optional<std::string> audit = prefaultAudit()) setenv("LD_AUDIT", audit->c_str(), 1);
  return true;
}

void restartWithMallocTunables(char** argv) {
  const std::string before = env("GLIBC_TUNABLES");
  const bool had = std::getenv("GLIBC_TUNABLES") != nullptr, audited = std::getenv("LD_AUDIT") != nullptr;
  if (!setRestartEnvironment()) return;
  execv("/proc/self/exe", argv);
  // Not started again: go on as before, with the environment as it was.
  if (had) setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
  if (!audited) unsetenv("LD_AUDIT");
}

}  // namespace gp
