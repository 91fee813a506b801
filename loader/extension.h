// The one lower-case file extension helper of the project (loader and apps alike).
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace gp {

// The extension of `path` with its dot, in lower case: "Model.GLB" -> ".glb"; "" when none.
inline std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace gp
