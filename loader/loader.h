// Reads a .gltf / .glb file into a gp::Scene. CPU only.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "environment/env_cache.h"
#include "exit_codes.h"
#include "image/image.h"
#include "scene.h"

namespace gp {

// Caps on what one input may make the loader read or allocate (docs/limits.md);
// `--limit file=MB,buffer=MB,pixels=N,decoded=MB` raises them.
struct LoadLimits {
  uint64_t file_bytes = uint64_t(256) << 20;  // the .gltf / .glb itself
  uint64_t buffer_bytes = uint64_t(256) << 20;  // each buffer and each file a URI names
  uint64_t pixels = kDefaultMaxImagePixels;  // each image, from its header
  uint64_t decoded_bytes = uint64_t(1) << 30;  // decoded images plus vertex data, in total
};

struct LoadOptions {
  LoadLimits limits;
  int scene = -1;  // glTF scene index; -1 = the file's default scene, else 0
  std::string env;  // "" = the file's environment; "none"; or a folder of six faces
  int env_size = 0;  // --env cube face size: 0 = a panorama's width / 4, a folder's own
  bool env_mips = false;  // also decode the light's specularImages mips 1.. (--roughness)
  bool decode_normal_maps = true;  // false when no rendered feature reads them
  bool decode_base_color = true;
  // --shading: which materials the pbr model shades (scene.h pbrShaded, at `part`); their
  // metallicRoughness, occlusion and emissive maps are decoded when decode_pbr_maps is set,
  // and the light's own mips when any drawn primitive is pbr. Set by the plan
  // (viewer/plan/environment_prep.h planLoad), one rule for every front end.
  Shading shading = Shading::Worksheet;
  int part = 4;
  bool decode_pbr_maps = true;
  // Called once the scene's materials, meshes, nodes and cameras are read, before any image
  // of the model is decoded: how many times to halve each image (by index; viewer/plan/
  // levels.h). Unset, or a shorter list: full size.
  std::function<std::vector<int>(const Scene&)> image_levels;
  // A batch's decoded --env environments: read here first, filled after a decode.
  EnvironmentCache* env_cache = nullptr;
};

// The exit codes of the command line (exit_codes.h) that a load can end in.
enum class LoadStatus { Ok = exit_code::kOk,
                        Input = exit_code::kInput,
                        Unsupported = exit_code::kUnsupported };
constexpr int exitCodeOf(LoadStatus status) { return int(status); }

struct LoadError {
  LoadStatus status = LoadStatus::Ok;
  std::string message;  // one sentence: file, glTF path of the object, what is wrong
};

// Parses, validates and decodes what the chosen scene uses. On failure returns
// false and fills `error`; warnings go to `scene->warnings`.
bool loadScene(const std::string& path, const LoadOptions& options, Scene* scene,
               LoadError* error);

// Files by their path relative to the asset's folder, for loadSceneFromMemory.
using MemoryFiles = std::map<std::string, std::vector<unsigned char>>;

// loadScene on bytes in memory: `name` stands for the file in messages, and the URIs the
// file names resolve in `files` (with the same checks and limits) instead of a folder.
// Nothing is read from or written to disk (the fuzz harness; an --env option still reads
// its folder or file).
bool loadSceneFromMemory(const std::string& name, const std::vector<unsigned char>& bytes,
                         const MemoryFiles& files, const LoadOptions& options, Scene* scene,
                         LoadError* error);

// Loads six cube faces from a folder (px nx py ny pz nz or posx ... negz; PNG, JPEG,
// HDR or EXR) as an environment. False + `err` when a face is missing or unreadable.
bool loadEnvironmentFolder(const std::string& dir, Environment* env, std::string* err);

// Converts decoded faces to the environment's texel form: 4-channel faces are
// RGBD (radiance = pow(rgb, 2.2) / a, in float); 3-channel faces stay sRGB.
// Checks that all faces are square and of one size. False + `err` otherwise.
bool prepareEnvironmentFaces(Environment* env, const std::string& what, std::string* err);

}  // namespace gp
