// Internal to loader/: the interfaces of the Draco and WebP decoder modules
// (gltf-preview-draco.so over libdraco, gltf-preview-webp.so over libwebp), opened on first
// use (module_open.h). Each function reports the library's reason in `reason`, without the
// glTF path (the caller builds the one line); each leaves its outputs empty on failure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "module_open.h"

namespace gp::detail {

// ---- Draco (KHR_draco_mesh_compression)

// One attribute the primitive's accessor declares: Draco's unique id, the accessor's
// component type (glTF code), its component count and whether it is normalized.
struct DracoRequest {
  int unique_id = 0;
  int component_type = 0;
  int components = 0;
  bool normalized = false;
};

struct DracoResult {
  uint64_t points = 0;  // the decoded mesh's point count
  uint64_t faces = 0;  // its triangle count
  std::vector<uint32_t> indices;  // faces * 3
  std::vector<std::vector<uint8_t>> attributes;  // per request: points * components values of its type
};

struct DracoApi {
  static constexpr ModuleId module{"gltf-preview-draco.so", "GP_DRACO_MODULE", "gp_draco_api", "Draco", 1};
  int version;
  // Decodes a Draco mesh. Fails (before any output is allocated) when the stream holds more
  // than `max_points` points or `max_faces` triangles, is a point cloud, or lacks a
  // requested attribute or has it with another component count.
  bool (*decode)(const uint8_t* data, size_t size, uint64_t max_points, uint64_t max_faces,
                 const std::vector<DracoRequest>& requests, DracoResult* out, std::string* reason);
};

// ---- WebP (EXT_texture_webp)

struct WebpApi {
  static constexpr ModuleId module{"gltf-preview-webp.so", "GP_WEBP_MODULE", "gp_webp_api", "WebP", 1};
  int version;
  // The header only: size and whether the image has alpha (4 channels, else 3).
  bool (*header)(const uint8_t* data, size_t size, int* width, int* height, int* channels, std::string* reason);
  // Decodes into `pixels` (width * height * channels bytes, top row first) after checking
  // width * height against `max_pixels`.
  bool (*decode)(const uint8_t* data, size_t size, uint64_t max_pixels, int* width, int* height, int* channels,
                 std::vector<uint8_t>* pixels, std::string* reason);
};

}  // namespace gp::detail
