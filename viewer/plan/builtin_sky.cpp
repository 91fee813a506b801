#include "builtin_sky.h"

#include <cstring>

#include "environment/brdf.h"
#include "environment/panorama.h"

namespace gp {

BrdfTable computeBrdfTable() {
  BrdfTable t;
  t.size = kBrdfTableSize;
  t.ab.resize(size_t(t.size) * size_t(t.size) * 2);
  for (int j = 0; j < t.size; ++j)
    for (int i = 0; i < t.size; ++i) {
      glm::dvec2 ab = brdf::splitSumBRDF((i + 0.5) / t.size, (j + 0.5) / t.size, kBrdfTableSamples);
      // A + B is the directional albedo of a white metal: at most 1. The 512-sample estimate
      // overshoots by up to about 1 % at grazing n.v for middle roughness; scaled back to 1.
      if (ab.x + ab.y > 1.0) ab /= ab.x + ab.y;
      t.ab[(size_t(j) * size_t(t.size) + size_t(i)) * 2] = float(ab.x);
      t.ab[(size_t(j) * size_t(t.size) + size_t(i)) * 2 + 1] = float(ab.y);
    }
  return t;
}

glm::vec3 builtinSky(glm::vec3 d) { return builtinSkyOf(d); }

std::array<Image, 6> bakeBuiltinEnvironment(int size) {
  std::array<Image, 6> faces;
  constexpr int k = 2;  // samples per texel and axis
  forEachFace([&](int f) {
    Image& img = faces[size_t(f)] = Image::floats(size, size, 3);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        glm::vec3 sum(0.0f);
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) {
            const glm::dvec3 c = cubeFaceDirection(f, -1.0 + (x + (i + 0.5) / k) * 2.0 / size,
                                                   -1.0 + (y + (j + 0.5) / k) * 2.0 / size);
            // The lookup rule reads world d at GL cube coordinate (-d.x, d.y, d.z).
            sum += builtinSky(glm::normalize(glm::vec3(float(-c.x), float(c.y), float(c.z))));
          }
        sum /= float(k * k);
        std::memcpy(&img.pixelsf[(size_t(y) * size_t(size) + size_t(x)) * 3], &sum[0], sizeof sum);
      }
  });
  return faces;
}

}  // namespace gp
