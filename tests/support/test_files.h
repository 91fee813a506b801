// Test support: paths in the source tree, scratch folders in the build tree, file bytes.
// Needs GP_SOURCE_DIR and GP_BINARY_DIR (tests/CMakeLists.txt's GP_TEST_DEFS).
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace gp::test {

// A path below the source tree, e.g. sourcePath("samples/worksheet/worksheet.gltf").
inline std::string sourcePath(const std::string& rel) { return std::string(GP_SOURCE_DIR) + "/" + rel; }

// An empty folder GP_BINARY_DIR/group/name, made anew for one test (ctest runs tests in
// parallel, so each test takes a name of its own).
inline std::filesystem::path scratchDir(const std::string& group, const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(GP_BINARY_DIR) / group / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The whole file, byte for byte (empty when it cannot be read).
inline std::string fileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace gp::test
