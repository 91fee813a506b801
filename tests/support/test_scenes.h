// Test support: analytic scene pieces shared by the unit and gl tests (no GL): the UV sphere
// of samples/README.md, constant images and environments defined by a function of the world
// direction.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "environment/panorama.h"
#include "scene.h"

namespace gp::test {

// The files of samples/pbr (samples/generate_samples.cpp writePbr), relative to the source
// tree: one sphere per roughness 0, 0.25, 0.5, 0.75, 1 for a dielectric and a metal, then all
// ten in one scene.
inline std::vector<std::string> pbrSampleFiles() {
  std::vector<std::string> out;
  for (const char* kind : {"dielectric", "metal"})
    for (const char* r : {"000", "025", "050", "075", "100"})
      out.push_back(std::string("samples/pbr/pbr_") + kind + "_r" + r + ".gltf");
  out.push_back("samples/pbr/pbr_spheres.gltf");
  return out;
}

// The UV sphere of samples/README.md (u = 0.5 + atan2(x, z) / 2 pi, v = acos(y) / pi,
// duplicated seam vertices, one pole vertex per segment) of `radius`, with analytic TANGENT
// (dP/du, w = +1), material 0.
inline Primitive uvSphere(int seg = 96, int rings = 48, double radius = 1.0) {
  constexpr double kPi = 3.14159265358979323846;
  Primitive p;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j <= seg; ++j) {
      const double u = (i == 0 || i == rings) ? (j + 0.5) / seg : double(j) / seg;
      const double theta = kPi * i / rings, phi = -kPi + 2.0 * kPi * u;
      const glm::dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      p.positions.push_back(glm::vec3(d * radius));
      p.normals.push_back(glm::vec3(d));
      p.texcoords0.push_back(glm::vec2(float(u), float(double(i) / rings)));
      p.tangents.push_back(glm::vec4(float(std::cos(phi)), 0.0f, float(-std::sin(phi)), 1.0f));
    }
  auto at = [&](int i, int j) { return uint32_t(i * (seg + 1) + j); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < seg; ++j) {
      // The north pole vertex of segment j is at(0, j), the south one at(rings, j).
      if (i == 0) p.indices.insert(p.indices.end(), {at(0, j), at(1, j), at(1, j + 1)});
      else p.indices.insert(p.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
      if (i > 0 && i + 1 < rings) p.indices.insert(p.indices.end(), {at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
    }
  p.material = 0;
  p.path = "test sphere";
  return p;
}

// An 8-bit RGB image of size x size texels of one value.
inline Image constantImage(glm::ivec3 texel, int size) {
  Image img;
  img.width = img.height = size;
  img.channels = 3;
  for (int i = 0; i < size * size; ++i)
    for (int c = 0; c < 3; ++c) img.pixels8.push_back(uint8_t(texel[c]));
  return img;
}

// Six float faces of `size` texels whose radiance is f(world direction) under the lookup rule
// (an unrotated light reads world d at GL cube coordinate (-d.x, d.y, d.z)).
template <class F>
Environment functionEnvironment(F f, int size = 16) {
  Environment env;
  env.source = "test environment";
  for (int face = 0; face < 6; ++face) {
    Image& img = env.faces[size_t(face)];
    img.width = img.height = size;
    img.channels = 3;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const double sc = -1.0 + (x + 0.5) * 2.0 / size, tc = -1.0 + (y + 0.5) * 2.0 / size;
        const glm::dvec3 c = cubeFaceDirection(face, sc, tc);
        const glm::vec3 v = f(glm::normalize(glm::dvec3(-c.x, c.y, c.z)));
        img.pixelsf.insert(img.pixelsf.end(), {v.x, v.y, v.z});
      }
  }
  return env;
}

}  // namespace gp::test
