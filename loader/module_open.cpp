#include "module_open.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace gp::detail {

std::vector<std::string> moduleCandidates(const char* file, const char* env_var) {
  namespace fs = std::filesystem;
  std::vector<std::string> candidates;
  if (const char* env = std::getenv(env_var)) candidates.push_back(env);
  char self[PATH_MAX] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    const fs::path dir = fs::path(std::string(self, size_t(n))).parent_path();
    candidates.push_back((dir / file).string());
    candidates.push_back((dir / ".." / "lib" / "gltf-preview" / file).string());
  }
#ifdef GP_MODULE_BUILD_DIR
  candidates.push_back(std::string(GP_MODULE_BUILD_DIR) + "/" + file);
#endif
  return candidates;
}

void* openModuleEntry(const char* file, const char* env_var, const char* symbol, bool (*accept)(void* entry),
                      std::string* failure) {
  const std::vector<std::string> candidates = moduleCandidates(file, env_var);
  failure->clear();
  for (const auto& c : candidates) {
    void* handle = dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      *failure = dlerror();
      continue;
    }
    void* entry = dlsym(handle, symbol);
    if (entry && accept(entry)) return entry;
    *failure = entry ? c + ": a gltf-preview module of another version"
                     : c + ": not a gltf-preview module (no " + symbol + ")";
    dlclose(handle);
  }
  if (failure->empty()) *failure = std::string(file) + " not found";
  return nullptr;
}

}  // namespace gp::detail
