// libFuzzer target: one input = one .gltf or .glb file, through gp::loadScene (the
// container checks, tinygltf, the validation pass, the builder and the image decodes).
// Relative URIs resolve in a work folder that holds the samples' buffers and images,
// so that mutated seeds still reach their external files.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "loader.h"

namespace fs = std::filesystem;

namespace {

fs::path g_input;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const fs::path work = fs::temp_directory_path() / ("gp-fuzz-" + std::to_string(getpid()));
  fs::create_directories(work);
  std::error_code ec;
  for (const char* dir : {"samples/worksheet", "samples/nissibeach", "tests/data/orientation", "tests/data/hostile"})
    for (const auto& e : fs::directory_iterator(fs::path(GP_SOURCE_DIR) / dir, ec)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && ext != ".gltf" && ext != ".glb")
        fs::copy_file(e.path(), work / e.path().filename(), fs::copy_options::skip_existing, ec);
    }
  g_input = work / "input.gltf";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(g_input, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  gp::LoadOptions options;
  // Tighter than the defaults, so that one input cannot take libFuzzer's memory limit.
  options.limits.file_bytes = 8u << 20;
  options.limits.buffer_bytes = 16u << 20;
  options.limits.pixels = 4096 * 4096;
  options.limits.decoded_bytes = 256u << 20;
  gp::Scene scene;
  gp::LoadError error;
  gp::loadScene(g_input.string(), options, &scene, &error);
  return 0;
}
