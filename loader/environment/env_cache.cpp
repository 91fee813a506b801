#include "environment/env_cache.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <vector>

namespace gp {
namespace fs = std::filesystem;

namespace {

bool stamp(const std::string& path, std::string* out) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return false;
  *out += std::to_string(uint64_t(st.st_size)) + ":" + std::to_string(int64_t(st.st_mtim.tv_sec)) + "." +
          std::to_string(int64_t(st.st_mtim.tv_nsec)) + "\n";
  return true;
}

}  // namespace

std::string EnvironmentCache::keyOf(const std::string& env, int env_size) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(env, ec);
  if (ec) return "";
  std::string key = canonical.string() + "\n" + std::to_string(env_size) + "\n";
  if (fs::is_directory(canonical, ec)) {
    std::vector<std::string> names;
    for (fs::directory_iterator it(canonical, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file(ec)) names.push_back(it->path().filename().string());
    if (ec) return "";
    std::sort(names.begin(), names.end());
    for (const std::string& n : names) {
      key += n + "=";
      if (!stamp((canonical / n).string(), &key)) return "";
    }
    return key;
  }
  return stamp(canonical.string(), &key) ? key : "";
}

const Environment* EnvironmentCache::find(const std::string& key) const {
  if (key.empty()) return nullptr;
  auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : &it->second;
}

void EnvironmentCache::put(const std::string& key, const Environment& env) {
  if (key.empty()) return;
  auto [it, fresh] = entries_.insert_or_assign(key, env);
  it->second.key = key;
  if (fresh) ++decodes_;
  ++copies_;
}

void EnvironmentCache::keepPrepared(const Environment& env) {
  if (env.key.empty()) return;
  auto it = entries_.find(env.key);
  if (it == entries_.end()) return;
  Environment& kept = it->second;
  if (kept.rough_levels.empty() && !env.rough_levels.empty()) {
    kept.rough_levels = env.rough_levels;
    ++copies_;
  }
  if (!kept.irradiance_sh && env.irradiance_sh) {
    kept.irradiance_sh = env.irradiance_sh;
    ++copies_;
  }
}

}  // namespace gp
