// The files a glTF names beside itself, for the code outside the loader that follows them (the
// window's reload watch, the batch manifest): the JSON of a .gltf or of a .glb's JSON chunk,
// and the URIs of its buffers and images that are not data: URIs. The loader itself resolves
// and confines URIs its own way (loader/gltf/fs_confine.h).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uri.h"

namespace gp {

// The JSON of a .gltf's bytes, or of a .glb's JSON chunk; discarded when neither parses.
inline nlohmann::json sceneJsonOf(const std::string& bytes) {
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    uint32_t len = 0, type = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    std::memcpy(&type, bytes.data() + 16, 4);
    if (type != 0x4E4F534Au || len > bytes.size() - 20) return nlohmann::json(nlohmann::json::value_t::discarded);
    return nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + len, nullptr, false);
  }
  return nlohmann::json::parse(bytes, nullptr, false);
}

// The files `doc` names by URI (buffers, then images), percent-decoded and normalised,
// relative to the scene's folder, each once, in the order of first mention.
inline std::vector<std::string> namedFiles(const nlohmann::json& doc) {
  std::vector<std::string> out;
  if (!doc.is_object()) return out;
  for (const char* kind : {"buffers", "images"}) {
    auto it = doc.find(kind);
    if (it == doc.end() || !it->is_array()) continue;
    for (const auto& item : *it) {
      if (!item.is_object()) continue;
      auto u = item.find("uri");
      if (u == item.end() || !u->is_string()) continue;
      const std::string uri = u->get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      const std::string rel = std::filesystem::path(percentDecode(uri)).lexically_normal().generic_string();
      if (std::find(out.begin(), out.end(), rel) == out.end()) out.push_back(rel);
    }
  }
  return out;
}

}  // namespace gp
