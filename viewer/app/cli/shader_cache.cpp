#include "cli/shader_cache.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "environment/prefilter.h"

namespace gp {
namespace fs = std::filesystem;

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : "";
}

// The folder exists (made here if need be) and this process may write it.
bool usable(const std::string& dir) {
  if (dir.empty()) return false;
  std::error_code ec;
  fs::create_directories(dir, ec);
  return fs::is_directory(dir, ec) && access(dir.c_str(), W_OK | X_OK) == 0;
}

// A folder in a place other users write too: made 0700 by us, never another user's or a link.
bool privateUsable(const std::string& parent, const std::string& dir) {
  if (mkdir(parent.c_str(), 0700) != 0 && errno != EEXIST) return false;
  struct stat st {};
  if (lstat(parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != getuid() || (st.st_mode & 077) != 0)
    return false;
  return usable(dir);
}

}  // namespace

std::string chooseShaderCacheDir() {
  if (std::string d = env("MESA_SHADER_CACHE_DIR"); !d.empty()) return d;
  const std::string xdg = env("XDG_CACHE_HOME"), home = env("HOME");
  const std::string mesa_default =
      !xdg.empty() ? xdg + "/mesa_shader_cache" : !home.empty() ? home + "/.cache/mesa_shader_cache"
                                                                : "";
  if (usable(mesa_default)) return mesa_default;
  if (const std::string project = defaultCacheDir(); !project.empty() && usable(project + "/mesa_shader_cache"))
    return project + "/mesa_shader_cache";
  if (const std::string run = env("XDG_RUNTIME_DIR"); !run.empty() && usable(run + "/gltf-preview/mesa_shader_cache"))
    return run + "/gltf-preview/mesa_shader_cache";
  std::string tmp = env("TMPDIR");
  if (tmp.empty()) tmp = "/var/tmp";
  const std::string own = tmp + "/gltf-preview-" + std::to_string(getuid());
  if (privateUsable(own, own + "/mesa_shader_cache")) return own + "/mesa_shader_cache";
  return "";
}

std::string prepareShaderCache() {
  const std::string dir = chooseShaderCacheDir();
  if (!dir.empty()) setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 1);
  return dir;
}

}  // namespace gp
