#include "environment_prep.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "cache_file.h"
#include "environment/brdf.h"
#include "environment/panorama.h"
#include "environment/sh9.h"

namespace gp {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr char kBrdfMagic[8] = {'G', 'P', 'B', 'R', 'D', 'F', '1', '\n'};
constexpr char kShMagic[8] = {'G', 'P', 'S', 'H', '9', 'E', '1', '\n'};

std::string brdfCacheFile(const std::string& dir) {
  if (dir.empty()) return "";
  return (fs::path(dir) / ("brdf-table-v2-" + std::to_string(kBrdfTableSize) + "x" + std::to_string(kBrdfTableSize) +
                           "-" + std::to_string(kBrdfTableSamples) + ".bin"))
      .string();
}

}  // namespace

void planLoad(const RenderSettings& s, LoadOptions* lo) {
  lo->decode_base_color = s.part >= 3;
  lo->decode_normal_maps = s.part >= 4;
  lo->shading = s.shading;
  lo->part = s.part;
  lo->decode_pbr_maps = s.part >= 3 && s.shading != Shading::Worksheet;
  lo->env_mips = s.roughness;
}

const BrdfTable& brdfTable(const std::string& cache_dir, const char** source) {
  static std::once_flag once;
  static BrdfTable table;
  static const char* made = "";
  std::call_once(once, [&] {
    if (embeddedBrdfTable(&table)) {
      made = "embedded";
      return;
    }
    const std::string file = brdfCacheFile(cache_dir);
    BrdfTable t;
    t.size = kBrdfTableSize;
    t.ab.resize(size_t(t.size) * size_t(t.size) * 2);
    if (!file.empty() && readCacheFile(file, kBrdfMagic, t.ab.data(), t.ab.size() * sizeof(float))) {
      bool finite = true;
      for (size_t i = 0; i + 1 < t.ab.size(); i += 2)
        finite = finite && std::isfinite(t.ab[i]) && std::isfinite(t.ab[i + 1]) && t.ab[i] >= 0.0f && t.ab[i + 1] >= 0.0f &&
                 t.ab[i] + t.ab[i + 1] <= 1.0f + 1e-6f;
      if (finite) {
        table = std::move(t);
        made = "cache";
        return;
      }
    }
    table = computeBrdfTable();
    made = "computed";
    if (!file.empty()) writeCacheFile(file, kBrdfMagic, table.ab.data(), table.ab.size() * sizeof(float));
  });
  if (source) *source = made;
  return table;
}

void prepareEnvironment(Scene* scene, const RenderSettings& settings, const PrepareOptions& o, PrepareInfo* info) {
  *info = PrepareInfo();
  info->needs = environmentNeeds(*scene, settings);
  const EnvironmentNeeds& n = info->needs;
  if (n.builtin_cube && !scene->environment) {
    const auto t = Clock::now();
    Environment env;
    env.source = "the built-in sky";
    std::array<glm::dvec3, 9> sh;
    if (embeddedBuiltinSky(&env.rough_levels, &sh)) {
      // What the faces give (the prefiltered levels and the coefficients) came with the
      // binary: no faces are made.
      env.irradiance_sh = sh;
      info->builtin_embedded = true;
    } else {
      env.faces = bakeBuiltinEnvironment(kBuiltinFaceSize);
      info->builtin_baked = true;
    }
    scene->environment = std::move(env);
    info->prefilter_ms += msSince(t);
  }
  if (n.prefiltered && scene->environment) {
    PrefilterOptions po;
    po.cache_dir = o.cache_dir;
    const auto t = Clock::now();
    prefilterEnvironment(&*scene->environment, po, &info->prefilter);
    info->prefilter_ms += msSince(t);
    info->prefiltered = !scene->environment->rough_levels.empty();
  }
  if (n.irradiance_sh && scene->environment) {
    Environment& env = *scene->environment;
    const auto t = Clock::now();
    if (env.irradiance_sh) {
      info->irradiance = info->builtin_embedded ? "embedded" : "light";
    } else {
      PrefilterOptions key;
      key.face_size = 0;
      key.levels = 9;
      key.samples = kShVersion;
      std::array<double, 27> raw{};
      if (!o.cache_dir.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "irradiance-%016llx.bin", (unsigned long long)prefilterHash(env, key));
        info->irradiance_cache_file = (fs::path(o.cache_dir) / name).string();
      }
      bool finite = false;
      if (!info->irradiance_cache_file.empty() &&
          readCacheFile(info->irradiance_cache_file, kShMagic, raw.data(), raw.size() * sizeof(double))) {
        finite = true;
        for (double v : raw) finite = finite && std::isfinite(v);
      }
      std::array<glm::dvec3, 9> sh;
      if (finite) {
        for (size_t i = 0; i < 9; ++i) sh[i] = glm::dvec3(raw[3 * i], raw[3 * i + 1], raw[3 * i + 2]);
        info->irradiance = "cache";
      } else {
        sh = projectIrradianceSH(env.faces);
        for (size_t i = 0; i < 9; ++i)
          for (int c = 0; c < 3; ++c) raw[3 * i + size_t(c)] = sh[i][c];
        info->irradiance = "projected";
        if (!info->irradiance_cache_file.empty() &&
            !writeCacheFile(info->irradiance_cache_file, kShMagic, raw.data(), raw.size() * sizeof(double)))
          info->irradiance_cache_file.clear();
      }
      env.irradiance_sh = sh;
    }
    info->irradiance_ms = msSince(t);
  }
  if (n.brdf_table) {
    const auto t = Clock::now();
    brdfTable(o.cache_dir, &info->brdf_source);
    info->brdf_ms = msSince(t);
  }
  if (o.env_cache && scene->environment) o.env_cache->keepPrepared(*scene->environment);
}

}  // namespace gp
