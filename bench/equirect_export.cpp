// Writes the environment of a scene as a 2:1 equirectangular image, for peer viewers that
// take panoramas (f3d's --hdri-file). Centre column toward -Z, top row toward +Y.
//   equirect_export SCENE OUT.png [WIDTH]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "image/image.h"
#include "loader.h"

namespace {

// Nearest-texel cube lookup (OpenGL face selection, faces top row first) of the lookup rule
// texture(env, transpose(R) * (-d.x, d.y, d.z)), in linear light.
struct LinearCube {
  std::vector<float> faces[6];
  int size = 0;
  glm::dmat3 rt{1.0};
  float intensity = 1.0f;
  explicit LinearCube(const gp::Environment& env)
      : size(env.faces[0].width),
        intensity(env.intensity) {
    rt = glm::transpose(glm::mat3_cast(env.rotation));
    for (int f = 0; f < 6; ++f) {
      const gp::Image& img = env.faces[size_t(f)];
      faces[f].resize(size_t(size) * size_t(size) * 3);
      for (size_t i = 0; i < faces[f].size(); ++i) {
        if (img.isFloat()) {
          faces[f][i] = img.pixelsf[i];
        } else {
          const float c = img.pixels8[i] / 255.0f;
          faces[f][i] = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
        }
      }
    }
  }
  glm::dvec3 lookup(const glm::dvec3& d) const {
    const glm::dvec3 c = rt * glm::dvec3(-d.x, d.y, d.z);
    const glm::dvec3 a = glm::abs(c);
    int face;
    double sc, tc, ma;
    if (a.x >= a.y && a.x >= a.z) {
      face = c.x > 0 ? 0 : 1;
      ma = a.x;
      sc = c.x > 0 ? -c.z : c.z;
      tc = -c.y;
    } else if (a.y >= a.z) {
      face = c.y > 0 ? 2 : 3;
      ma = a.y;
      sc = c.x;
      tc = c.y > 0 ? c.z : -c.z;
    } else {
      face = c.z > 0 ? 4 : 5;
      ma = a.z;
      sc = c.z > 0 ? c.x : -c.x;
      tc = -c.y;
    }
    const int x = std::clamp(int((sc / ma + 1.0) * 0.5 * size), 0, size - 1);
    const int y = std::clamp(int((tc / ma + 1.0) * 0.5 * size), 0, size - 1);
    const float* p = &faces[face][(size_t(y) * size_t(size) + size_t(x)) * 3];
    return glm::dvec3(p[0], p[1], p[2]) * double(intensity);
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: equirect_export SCENE OUT.png [WIDTH]\n");
    return 1;
  }
  const int w = argc > 3 ? std::stoi(argv[3]) : 2048, h = w / 2;
  gp::Scene scene;
  gp::LoadError e;
  if (!gp::loadScene(argv[1], {}, &scene, &e)) {
    std::fprintf(stderr, "%s\n", e.message.c_str());
    return 2;
  }
  if (!scene.environment) {
    std::fprintf(stderr, "%s: the scene has no cube environment\n", argv[1]);
    return 2;
  }
  const LinearCube cube(*scene.environment);
  std::vector<uint8_t> px(size_t(w) * size_t(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double phi = (double(x) + 0.5) / w * 2.0 * M_PI - M_PI, theta = (double(y) + 0.5) / h * M_PI;
      const glm::dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
      const glm::dvec3 c = cube.lookup(d);
      for (int k = 0; k < 3; ++k) {
        const double l = std::clamp(c[k], 0.0, 1.0);
        const double s = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
        px[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(k)] = uint8_t(std::lround(s * 255.0));
      }
    }
  std::string err;
  if (!gp::writeImage(argv[2], w, h, 3, px.data(), &err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 7;
  }
  return 0;
}
