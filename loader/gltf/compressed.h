// Internal to loader/ (includes tiny_gltf.h): the compression extensions, decoded into plain
// glTF data before the one validation pass (validate.h), so that everything after sees
// ordinary buffers, bufferViews and accessors:
//   EXT_meshopt_compression   bufferViews decoded with libmeshoptimizer (linked: 108 KB);
//   KHR_draco_mesh_compression primitives decoded with libdraco (gltf-preview-draco.so);
//   EXT_texture_webp          a texture's WebP source preferred over its fallback `source`
//                             (decoded by gltf-preview-webp.so, image.h).
// Every count, offset, stride, length and mode of the extension JSON is checked before a
// decoder runs, and every decoded byte counts against LoadLimits::decoded_bytes.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "loader.h"
#include "scene.h"

namespace gp::detail {

constexpr const char* kMeshopt = "EXT_meshopt_compression";
constexpr const char* kDraco = "KHR_draco_mesh_compression";
constexpr const char* kWebp = "EXT_texture_webp";
constexpr const char* kBasisu = "KHR_texture_basisu";

// Buffers the file marks as EXT_meshopt_compression fallbacks, by index: their declared
// byteLength (the data they stand for is never read).
using FallbackBuffers = std::map<size_t, uint64_t>;

// What tinygltf must not see as it is. When the file's JSON marks a buffer as a meshopt
// fallback, or has Draco primitives whose indices accessor has no bufferView, writes to
// `out` a copy of the file in which each fallback buffer is a 4-byte data: URI (so that
// tinygltf reads no file and no BIN chunk for it; `fallbacks` gets their declared lengths)
// and each such indices accessor names the Draco bufferView (tinygltf refuses indices
// without one; decodeCompressed replaces it), and returns true. False, and nothing
// written, when neither occurs. Throws Failure on a malformed fallback.
bool prepareCompressedJson(const std::vector<unsigned char>& bytes, std::vector<unsigned char>* out,
                           FallbackBuffers* fallbacks);

// Decodes the compressed bufferViews and Draco primitives of `m` into new buffers, points
// the bufferViews and accessors at them and resolves EXT_texture_webp sources. Throws
// Failure (with the glTF path of the extension object) on the first problem. Returns the
// decoded byte count, which the validation adds to its decoded budget.
uint64_t decodeCompressed(tinygltf::Model* m, const FallbackBuffers& fallbacks, const LoadOptions& options,
                          std::vector<DecodedStream>* streams, std::vector<std::string>* warnings);

}  // namespace gp::detail
