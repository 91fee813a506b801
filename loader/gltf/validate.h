// Internal to loader/ (includes tiny_gltf.h; no public header includes it): the one
// validation pass over a parsed tinygltf::Model, run before anything is decoded,
// and the container checks run before tinygltf sees the bytes.
#pragma once

#include <tiny_gltf.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "loader.h"

namespace gp::detail {

// Thrown inside the loader only; loadScene turns it into a LoadError.
struct Failure {
  LoadStatus status;
  std::string path;  // glTF path of the object
  std::string message;  // what is wrong
};

[[noreturn]] void fail(std::string path, std::string message,
                       LoadStatus status = LoadStatus::Input);

// "array[i]", the glTF path of an element.
std::string idx(const char* array, size_t i);

// Deepest JSON nesting ([ and {) accepted before tinygltf's recursive parser runs.
constexpr int kMaxJsonDepth = 128;
// Deepest node hierarchy accepted (the scene walk recurses per level).
constexpr int kMaxNodeDepth = 1000;

// Scans JSON text for its nesting depth, strings and escapes skipped, without
// parsing it. Throws Failure at "" naming `where` when deeper than kMaxJsonDepth.
void checkJsonDepth(const unsigned char* json, size_t size, const std::string& where);

// Refuses (LoadStatus::Unsupported) a required extension the tool does not render,
// read from the JSON before tinygltf parses it (tinygltf may fail on its data first).
void checkRequiredExtensions(const unsigned char* json, size_t size);

// Checks a GLB header and its chunk lengths (overflow-safe) and the JSON chunk's
// depth. Throws Failure on the first problem.
void checkGlbContainer(const std::vector<unsigned char>& bytes);

// What loadScene runs on a file's bytes before tinygltf sees them: the GLB container, or
// the JSON's first byte, depth and required extensions. Throws Failure on the first problem.
void prescan(const std::vector<unsigned char>& bytes);

// Reads accessors of a validated model as doubles (normalised integers mapped to
// [0, 1] or [-1, 1], sparse substitution applied). Bounds are re-checked cheaply.
class AccessorReader {
 public:
  explicit AccessorReader(const tinygltf::Model& m)
      : m_(m) {}
  // `count` x componentCount doubles of accessor `index`.
  std::vector<double> read(int index) const;

 private:
  const unsigned char* viewData(int view_index, const std::string& what) const;
  const tinygltf::Model& m_;
};

int componentCount(int type);
int componentSize(int component_type);

// An EXT_lights_image_based light as the validation pass checked it: the builder takes these
// values and does not walk the light's JSON again.
struct CheckedLight {
  std::string path;  // "extensions.EXT_lights_image_based.lights[i]"
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // normalised (w, x, y, z)
  float intensity = 1.0f;
  std::optional<std::array<glm::dvec3, 9>> irradiance;  // irradianceCoefficients as written
  int size = 0;  // specularImageSize
  std::vector<std::array<int, 6>> faces;  // specularImages: per mip, each face's image
};

// What the validation pass found out for the builder.
struct Validation {
  int scene_index = -1;  // the chosen scene; -1 when the file has none
  std::vector<int> roots;  // its root nodes
  std::vector<bool> image_used;  // decoded for the chosen scene and options
  bool any_pbr = false;  // a drawn primitive is shaded by the pbr model (LoadOptions::shading)
  int ibl_light = -1;  // the scene's EXT_lights_image_based light, -1 = none
  CheckedLight light;  // that light's checked values (when ibl_light >= 0)
  std::vector<std::pair<int, int>> image_sizes;  // each image's header size; 0x0 when unreadable
  std::vector<Scene::ImageHeader> image_headers;  // and its channels (Scene::image_headers)
};

struct ValidationInput {
  const LoadOptions* options = nullptr;
  const std::vector<std::string>* image_problems = nullptr;  // from the image hook
  const std::map<std::string, std::string>* uri_refusals = nullptr;  // from FsConfine
  uint64_t predecoded_bytes = 0;  // what the compression extensions decoded (compressed.h)
  std::vector<DecodedStream>* streams = nullptr;  // WebP images are added here
};

// Validates the whole model (every object, reached or not): indices in range,
// byte ranges, attribute types and counts, index values, the node graph, finite
// numbers, images against the limits, EXT_lights_image_based. Throws Failure on
// the first fatal problem; recoverable oddities are appended to `warnings` as
// "path: what".
Validation validateModel(const tinygltf::Model& m, const ValidationInput& in,
                         std::vector<std::string>* warnings);

}  // namespace gp::detail
