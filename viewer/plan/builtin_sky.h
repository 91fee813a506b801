// The built-in sky and the split-sum BRDF table: their definitions, and what pbr reads of
// them, made once at build time (gp_bake_builtin, viewer/plan/bake_builtin_main.cpp) and
// embedded in the binary (builtin_data.cpp), so that no run computes or caches them. No GL.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene.h"

namespace gp {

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

BrdfTable computeBrdfTable();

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

// The built-in sky's cube for pbr: 128-pixel faces. One texel is about 0.7 degrees at a
// face's centre, under the sun's 2.6-degree radius, and the prefilter's level 0 is 128 pixels
// anyway.
constexpr int kBuiltinFaceSize = 128;
// Hashed with the faces in the irradiance cache's names and written in the embedded data: a
// change of the projection's definition renames its cache files.
constexpr int kShVersion = 1;

// The embedded data: this header, the level sizes (int32 each), each level's six faces as
// linear float RGB (size * size * 3 floats a face, GL face order), the nine irradiance
// coefficients (27 doubles) and the BRDF table (size * size * 2 floats), in host byte order.
struct BuiltinBlobHeader {
  char magic[8];  // "GPBUILT1"
  int32_t bake_face_size;  // kBuiltinFaceSize
  int32_t prefilter_face_size, prefilter_levels, prefilter_samples;  // PrefilterOptions
  int32_t level_count;  // levels written (the prefilter's sizes)
  int32_t sh_version;  // kShVersion
  int32_t brdf_size, brdf_samples;  // kBrdfTableSize, kBrdfTableSamples
};
constexpr char kBuiltinBlobMagic[8] = {'G', 'P', 'B', 'U', 'I', 'L', 'T', '1'};

// The built-in sky's prefiltered levels and irradiance coefficients, and the BRDF table, as
// the binary embeds them: false (nothing filled) when it embeds none, or data made with other
// parameters than this build's.
bool embeddedBuiltinSky(std::vector<std::array<Image, 6>>* levels, std::array<glm::dvec3, 9>* sh);
bool embeddedBrdfTable(BrdfTable* table);

}  // namespace gp
