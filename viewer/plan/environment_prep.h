// What a scene's lighting needs before the upload, prepared in one place for every front end
// (render, thumbnail, the window, batches; docs/pbr.md): the decode flags of the load, and
// after it the prefiltered cube, the irradiance coefficients and the split-sum BRDF table,
// each only where environmentNeeds (settings.h) says a variant reads it, each computed once
// and cached on disk as the prefilter is. No GL.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "environment/prefilter.h"
#include "loader.h"
#include "settings.h"

namespace gp {

// The loader's decode flags for `settings`: the base colour from Part 3, normal maps from
// Part 4, the pbr maps of the materials the pbr model shades, the light's mips for
// --roughness (and, decided by the loader, for pbr).
void planLoad(const RenderSettings& settings, LoadOptions* options);

// The split-sum BRDF table (Karis 2013): kBrdfTableSize x kBrdfTableSize texels of (A, B),
// row j = roughness (j + 0.5) / size, column i = n.v (i + 0.5) / size, each from
// brdf::splitSumBRDF with kBrdfTableSamples GGX samples, A + B scaled back to 1 where the
// estimate overshoots it. The specular light of the pbr model is prefiltered(r) * (F0 A + B).
constexpr int kBrdfTableSize = 64;
constexpr int kBrdfTableSamples = 512;
struct BrdfTable {
  int size = 0;
  std::vector<float> ab;  // size * size * 2, row-major, roughness rows
};

// The process's table: read from `cache_dir` (brdf-table-v2-64x64-512.bin), else computed and
// written there ("" = no cache); computed once per process either way. `from_cache` says
// which happened on the first call.
const BrdfTable& brdfTable(const std::string& cache_dir, bool* from_cache = nullptr);

struct PrepareOptions {
  std::string cache_dir;  // "" = no cache (--no-cache)
  // A batch's --env cache (the loader's LoadOptions::env_cache): what is prepared for a kept
  // environment is kept there too, for the next file (EnvironmentCache::keepPrepared).
  EnvironmentCache* env_cache = nullptr;
};

struct PrepareInfo {
  EnvironmentNeeds needs;
  bool prefiltered = false;  // rough levels are there (the light's, the cache's or computed)
  PrefilterInfo prefilter;
  const char* irradiance = "";  // "light" (irradianceCoefficients), "cache", "projected" or ""
  std::string irradiance_cache_file;
  bool builtin_baked = false;  // the built-in sky was baked into a cube for pbr
  bool brdf_from_cache = false;
  double prefilter_ms = 0.0, irradiance_ms = 0.0, brdf_ms = 0.0;
};

// Fills what environmentNeeds(scene, settings) asks for: scene->environment's rough levels
// (prefilterEnvironment), its irradiance_sh (the light's coefficients, else the projection of
// its faces, cached) and the BRDF table; for the built-in sky, a baked cube first
// (bakeBuiltinEnvironment). Nothing for a scene that needs none of them. Then, with
// options.env_cache, what it added to a kept environment goes into the cache.
void prepareEnvironment(Scene* scene, const RenderSettings& settings, const PrepareOptions& options,
                        PrepareInfo* info);

// The built-in analytic sky of preview.frag (builtinEnvironment) on the CPU, as six linear
// float faces of `size` texels (2 x 2 samples a texel) in GL face slots, such that the lookup
// rule of conventions.md with an unrotated light returns the sky's world direction.
std::array<Image, 6> bakeBuiltinEnvironment(int size);
glm::vec3 builtinSky(glm::vec3 d);  // the shader's function, in float

// preview.frag's builtinEnvironment line for line, in float (builtinSky, the shader's
// precision) or double (the CPU reference's builtinEnvironmentReference).
template <class T>
glm::vec<3, T> builtinSkyOf(const glm::vec<3, T>& d) {
  using V = glm::vec<3, T>;
  const T pi = T(3.14159265358979323846);
  const V zenith(T(0.10), T(0.25), T(0.65)), horizon(T(0.80), T(0.82), T(0.85)), ground(T(0.22), T(0.16), T(0.10));
  const T y = std::clamp(d.y, T(-1), T(1));
  V c;
  if (y >= T(0)) {
    c = glm::mix(horizon, zenith, std::pow(y, T(0.5)));
  } else {
    const T cells = std::floor(std::atan2(d.z, d.x) * T(8) / pi) + std::floor(std::asin(y) * T(8) / pi);
    const T m = cells - T(2) * std::floor(cells / T(2));  // GLSL mod(cells, 2.0)
    c = glm::mix(horizon * T(0.5), ground, std::pow(-y, T(0.35))) * (m < T(0.5) ? T(1) : T(0.6));
  }
  const T sun = glm::dot(d, glm::normalize(V(T(0.5), T(0.6), T(0.62))));
  return sun > T(0.9990) ? V(T(4)) : c;
}

}  // namespace gp
