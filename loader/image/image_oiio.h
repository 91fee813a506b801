// Internal to loader/: the OpenImageIO half of the image module, built as a separate shared
// module (gltf-preview-oiio.so) and opened on first use, so that a PNG/JPEG render never
// loads OpenImageIO's ~260 libraries (0.28 s and 128 MB before main()).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "image/image.h"
#include "module_open.h"

namespace gp {

// The module's functions; the same contracts as their namesakes in image.h.
struct OiioApi {
  // Opened by detail::moduleApi<OiioApi> (module_open.h) on first use.
  static constexpr detail::ModuleId module{"gltf-preview-oiio.so", "GP_OIIO_MODULE", "gp_oiio_api", "OpenImageIO", 1};
  int version;
  bool (*decode)(const std::vector<uint8_t>& bytes, const char* ext, const std::string& what,
                 Image* out, std::string* err);
  bool (*probe)(const std::vector<uint8_t>& bytes, const char* ext, const std::string& what,
                ImageProbe* out, std::string* err);
  bool (*write)(const std::string& path, int width, int height, int channels,
                const uint8_t* pixels, std::string* err);
  bool (*compare)(const std::string& a, const std::string& b, double fail_threshold,
                  const std::string& diff_path, CompareStats* stats, std::string* err);
};

}  // namespace gp
