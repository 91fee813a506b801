// libFuzzer target: the checks loadScene runs on a file's bytes before tinygltf sees them
// (gp::detail::prescan: the GLB header and chunk lengths, the JSON depth scan, the
// extensionsRequired scan). Fast: nothing is parsed into a model.
#include <cstdint>
#include <vector>

#include "gltf/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    gp::detail::prescan(std::vector<unsigned char>(data, data + size));
  } catch (const gp::detail::Failure&) {
  }
  return 0;
}
