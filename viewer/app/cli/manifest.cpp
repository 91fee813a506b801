#include "cli/manifest.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "scene_files.h"

namespace gp {
namespace fs = std::filesystem;

namespace {

constexpr const char* kPrefix = ".gltf-preview-manifest";

std::string hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

bool readAll(const std::string& path, std::string* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return !f.bad();
}

}  // namespace

std::string manifestFileName(const Shard& shard) {
  if (!shard.active()) return std::string(kPrefix) + ".json";
  return std::string(kPrefix) + ".shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) +
         ".json";
}

bool isManifestFileName(const std::string& name) {
  const std::string p = kPrefix;
  return name.size() >= p.size() + 5 && name.compare(0, p.size(), p) == 0 &&
         name.compare(name.size() - 5, 5, ".json") == 0 && (name[p.size()] == '.');
}

std::string fileHash(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "missing";
  uint64_t h = 14695981039346656037ull;
  char buf[1 << 16];
  while (f) {
    f.read(buf, sizeof buf);
    const std::streamsize n = f.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;
    }
  }
  if (f.bad()) return "missing";
  return hex(h);
}

nlohmann::json inputFiles(const std::string& input, const std::string& env) {
  nlohmann::json files = nlohmann::json::object();
  std::string bytes;
  if (!readAll(input, &bytes)) {
    files[fs::path(input).filename().string()] = "missing";
    return files;
  }
  // The scene by its file name and what it references by URI: the same library under
  // another folder, or named by another path, has the same entries.
  files[fs::path(input).filename().string()] = hex(stableHash(bytes));
  const fs::path base = fs::path(input).parent_path();
  for (const std::string& rel : namedFiles(sceneJsonOf(bytes))) files["uri:" + rel] = fileHash((base / rel).string());
  if (!env.empty() && env != "none") {
    std::error_code ec;
    if (fs::is_directory(env, ec)) {
      std::vector<std::string> faces;
      for (fs::directory_iterator it(env, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec)) faces.push_back(it->path().string());
      std::sort(faces.begin(), faces.end());
      for (const auto& f : faces) files["env:" + f] = fileHash(f);
    } else {
      files["env:" + env] = fileHash(env);
    }
  }
  return files;
}

std::string pixelOptionsHash(const Options& o, const std::string& version) {
  std::string bg = "default";
  if (o.background) {
    bg = std::to_string(int(o.background->mode));
    for (int i = 0; i < 3; ++i) bg += "," + std::to_string(o.background->color[i]);
  }
  const nlohmann::json key = {{"version", version}, {"size", {o.width, o.height}}, {"scene", o.scene}, {"camera", o.camera}, {"part", o.part}, {"env", o.env}, {"background", bg}, {"tangent_frame", int(o.tangent_frame)}, {"msaa", o.msaa}, {"ssaa", o.ssaa}, {"backend", o.backend}, {"renderer", o.renderer}, {"env_size", o.env_size}, {"env_rotate", o.env_rotate}, {"exposure", o.exposure}, {"tonemap", int(o.tone_map)}, {"roughness", o.roughness},
                              // --shading as it resolves (an explicit --part means worksheet).
                              {"shading", int(renderSettings(o).shading)},
                              {"spp", o.spp}};
  return hex(stableHash(key.dump()));
}

void Manifest::load(const std::string& dir, const std::string& own, std::vector<std::string>* errors) {
  std::error_code ec;
  std::vector<fs::path> found;
  for (fs::directory_iterator it(dir.empty() ? "." : dir, ec), end; !ec && it != end; it.increment(ec))
    if (isManifestFileName(it->path().filename().string())) found.push_back(it->path());
  std::sort(found.begin(), found.end());
  for (const fs::path& p : found) {
    std::string bytes;
    if (!readAll(p.string(), &bytes)) {
      errors->push_back(p.string() + ": cannot read the manifest; its files are rendered again");
      continue;
    }
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(bytes);
    } catch (const nlohmann::json::parse_error& e) {
      errors->push_back(p.string() + ": the manifest is not valid JSON (at byte " + std::to_string(e.byte) +
                        "); its files are rendered again");
      continue;
    } catch (const nlohmann::json::exception&) {
      errors->push_back(p.string() + ": the manifest is not valid JSON; its files are rendered again");
      continue;
    }
    auto it = doc.is_object() ? doc.find("entries") : doc.end();
    if (!doc.is_object() || it == doc.end() || !it->is_object()) {
      errors->push_back(p.string() + ": the manifest has no \"entries\" object; its files are rendered again");
      continue;
    }
    const bool mine = p.filename().string() == own;
    size_t malformed = 0;
    for (auto e = it->begin(); e != it->end(); ++e) {
      const nlohmann::json& j = *e;
      const bool ok = j.is_object() && j.contains("files") && j["files"].is_object() && j.contains("options") &&
                      j["options"].is_string() && j.contains("output") && j["output"].is_string();
      if (!ok) {
        ++malformed;
        continue;
      }
      entries_.emplace(e.key(), j);
      if (mine) own_[e.key()] = j;
    }
    if (malformed > 0)
      errors->push_back(p.string() + ": the manifest has " + std::to_string(malformed) +
                        " malformed entries; their files are rendered again");
  }
}

const nlohmann::json* Manifest::find(const std::string& output, const nlohmann::json& files,
                                     const std::string& options, const std::string& output_path) const {
  auto [b, e] = entries_.equal_range(output);
  if (b == e) return nullptr;
  std::string out_hash;
  for (auto it = b; it != e; ++it) {
    const nlohmann::json& j = it->second;
    if (j.value("options", "") != options || !j.contains("files") || j["files"] != files) continue;
    if (out_hash.empty()) out_hash = fileHash(output_path);
    if (out_hash != "missing" && j.value("output", "") == out_hash) return &j;
  }
  return nullptr;
}

bool Manifest::upToDate(const std::string& output, const nlohmann::json& files, const std::string& options,
                        const std::string& output_path) const {
  return find(output, files, options, output_path) != nullptr;
}

nlohmann::json Manifest::entry(const std::string& input, const nlohmann::json& files, const std::string& options,
                               const std::string& output_path) {
  return {{"input", input}, {"files", files}, {"options", options}, {"output", fileHash(output_path)}};
}

std::string manifestJson(const std::map<std::string, nlohmann::json>& entries, const std::string& version) {
  nlohmann::json doc = {{"manifest", 1}, {"tool", "gltf-preview " + version}, {"entries", nlohmann::json::object()}};
  for (const auto& [name, e] : entries) doc["entries"][name] = e;
  return doc.dump(1) + "\n";
}

}  // namespace gp
