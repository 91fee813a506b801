// GGX-prefiltered environment levels for rough metals (--roughness), computed on the CPU once
// per environment and cached on disk by content hash (docs/environments.md). No GL.
#pragma once

#include <cstdint>
#include <string>

#include "scene.h"

namespace gp {

struct PrefilterOptions {
  int face_size = 128;  // level 0 (roughness 0); smaller when the environment is smaller
  int levels = 6;  // roughness 0, 0.2, ..., 1 (fewer where the faces run out)
  int samples = 64;  // GGX importance samples per texel, from a filtered source
  std::string cache_dir;  // "" = no cache; see defaultCacheDir
};

struct PrefilterInfo {
  bool computed = false;  // false: the light's own mips, or the cache, supplied them
  bool from_cache = false;
  std::string cache_file;  // the file read or written; "" when none
};

// $XDG_CACHE_HOME/gltf-preview, else $HOME/.cache/gltf-preview; "" when neither is set.
std::string defaultCacheDir();

// The six faces resampled to size x size texels as linear float RGB (8-bit faces are sRGB
// decoded first); each texel averages a grid of bilinear samples over its patch of the source.
std::array<Image, 6> resampleFaces(const std::array<Image, 6>& faces, int size);

// A 64-bit content hash of the environment's faces, intensity excluded, and of `options`
// (not its cache_dir): the name of its cache file.
uint64_t prefilterHash(const Environment& env, const PrefilterOptions& options);

// Fills env->rough_levels unless it is already filled (the light's own mips): level i is
// the GGX prefilter of the faces for roughness i / (levels - 1), linear float RGB, each level
// half the size of the one before. Reads and writes options.cache_dir when it is set; a
// cache that cannot be read or written is silently skipped.
void prefilterEnvironment(Environment* env, const PrefilterOptions& options, PrefilterInfo* info);

}  // namespace gp
