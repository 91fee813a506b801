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

#include "builtin_sky.h"
#include "environment/prefilter.h"
#include "loader.h"
#include "settings.h"

namespace gp {

// The loader's decode flags for `settings`: the base colour from Part 3, normal maps from
// Part 4, the pbr maps of the materials the pbr model shades, the light's mips for
// --roughness (and, decided by the loader, for pbr).
void planLoad(const RenderSettings& settings, LoadOptions* options);

// The process's table (computeBrdfTable): the one embedded in the binary, else read from
// `cache_dir` (brdf-table-v2-64x64-512.bin), else computed and written there ("" = no cache);
// made once per process. `source` says which happened on the first call: "embedded",
// "cache" or "computed".
const BrdfTable& brdfTable(const std::string& cache_dir, const char** source = nullptr);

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
  // "light" (irradianceCoefficients), "embedded" (the built-in sky's), "cache", "projected" or ""
  const char* irradiance = "";
  std::string irradiance_cache_file;
  bool builtin_embedded = false;  // the built-in sky's levels and coefficients came with the binary
  bool builtin_baked = false;  // the built-in sky was baked into a cube for pbr (none embedded)
  const char* brdf_source = "";  // brdfTable's `source`
  double prefilter_ms = 0.0, irradiance_ms = 0.0, brdf_ms = 0.0;
};

// Fills what environmentNeeds(scene, settings) asks for: scene->environment's rough levels
// (prefilterEnvironment), its irradiance_sh (the light's coefficients, else the projection of
// its faces, cached) and the BRDF table; for the built-in sky, what the binary embeds
// (embeddedBuiltinSky), else a baked cube first (bakeBuiltinEnvironment). Nothing for a scene that needs none of them. Then, with
// options.env_cache, what it added to a kept environment goes into the cache.
void prepareEnvironment(Scene* scene, const RenderSettings& settings, const PrepareOptions& options,
                        PrepareInfo* info);

}  // namespace gp
