// libFuzzer target: one input = one .gltf or .glb file, through gp::loadSceneFromMemory
// (the container checks, tinygltf, the validation pass, the builder and the image
// decodes), with nothing written to or read from disk per input. Relative URIs resolve
// in memory, in the small buffers and images of the samples and of tests/data, read
// once at start, so that mutated seeds still reach external files.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "loader.h"

namespace fs = std::filesystem;

namespace {

gp::MemoryFiles g_files;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::error_code ec;
  for (const char* dir : {"samples/worksheet", "tests/data/orientation", "tests/data/hostile", "fuzz/seeds/loader"})
    for (const auto& e : fs::directory_iterator(fs::path(GP_SOURCE_DIR) / dir, ec)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || ext == ".gltf" || ext == ".glb" || e.file_size() > (256u << 10)) continue;
      std::ifstream in(e.path(), std::ios::binary);
      g_files[e.path().filename().string()] =
          std::vector<unsigned char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gp::LoadOptions options;
  // Tighter than the defaults, so that one input cannot take libFuzzer's memory limit.
  options.limits.file_bytes = 8u << 20;
  options.limits.buffer_bytes = 16u << 20;
  options.limits.pixels = 2048 * 2048;
  options.limits.decoded_bytes = 128u << 20;
  gp::Scene scene;
  gp::LoadError error;
  gp::loadSceneFromMemory("input.gltf", std::vector<unsigned char>(data, data + size), g_files, options, &scene,
                          &error);
  return 0;
}
