#include "environment/sh9.h"

#include <algorithm>
#include <cmath>

#include "environment/panorama.h"
#include "image/srgb.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The solid angle of the part of a cube face at distance 1 between the corner (0, 0) and
// (x, y): its integral of 1 / (1 + x^2 + y^2)^(3/2).
double cornerSolidAngle(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }

}  // namespace

std::array<double, 9> shBasis(const glm::dvec3& d) {
  // The constants exactly: 1 / (2 sqrt(pi)), sqrt(3 / (4 pi)), sqrt(15 / pi) / 2,
  // sqrt(5 / pi) / 4, sqrt(15 / pi) / 4.
  static const double c0 = 0.5 / std::sqrt(kPi), c1 = std::sqrt(3.0 / (4.0 * kPi)),
                      c2 = 0.5 * std::sqrt(15.0 / kPi), c20 = 0.25 * std::sqrt(5.0 / kPi),
                      c22 = 0.25 * std::sqrt(15.0 / kPi);
  return {c0,
          c1 * d.y,
          c1 * d.z,
          c1 * d.x,
          c2 * d.x * d.y,
          c2 * d.y * d.z,
          c20 * (3.0 * d.z * d.z - 1.0),
          c2 * d.x * d.z,
          c22 * (d.x * d.x - d.y * d.y)};
}

SH9 projectIrradianceSH(const std::array<Image, 6>& faces) {
  std::array<SH9, 6> per_face{};
  double lut[256];
  for (int i = 0; i < 256; ++i) lut[i] = srgbToLinear(double(i) / 255.0);
  forEachFace([&](int f) {
    const Image& img = faces[size_t(f)];
    SH9& acc = per_face[size_t(f)];
    acc.fill(glm::dvec3(0.0));
    if (img.width <= 0 || img.height <= 0 || img.channels <= 0) return;
    const size_t n = size_t(img.width) * size_t(img.height) * size_t(img.channels);
    if (img.isFloat() ? img.pixelsf.size() < n : img.pixels8.size() < n) return;
    const double dx = 2.0 / img.width, dy = 2.0 / img.height;
    for (int y = 0; y < img.height; ++y) {
      const double t0 = -1.0 + y * dy, t1 = t0 + dy;
      for (int x = 0; x < img.width; ++x) {
        const double s0 = -1.0 + x * dx, s1 = s0 + dx;
        const double omega = cornerSolidAngle(s0, t0) - cornerSolidAngle(s0, t1) -
                             cornerSolidAngle(s1, t0) + cornerSolidAngle(s1, t1);
        const glm::dvec3 d = glm::normalize(cubeFaceDirection(f, s0 + 0.5 * dx, t0 + 0.5 * dy));
        const size_t p = (size_t(y) * size_t(img.width) + size_t(x)) * size_t(img.channels);
        glm::dvec3 l;
        for (int c = 0; c < 3; ++c) {
          const size_t src = p + size_t(std::min(c, img.channels - 1));
          l[c] = img.isFloat() ? double(img.pixelsf[src]) : lut[img.pixels8[src]];
        }
        const std::array<double, 9> y9 = shBasis(d);
        for (size_t k = 0; k < 9; ++k) acc[k] += l * (y9[k] * std::abs(omega));
      }
    }
  });
  SH9 sh;
  sh.fill(glm::dvec3(0.0));
  for (const SH9& acc : per_face)
    for (size_t k = 0; k < 9; ++k) sh[k] += acc[k];
  const double band[3] = {kPi, 2.0 * kPi / 3.0, kPi / 4.0};
  for (size_t k = 0; k < 9; ++k) sh[k] *= band[k == 0 ? 0 : k < 4 ? 1
                                                                  : 2];
  return sh;
}

glm::dvec3 evalIrradianceSH(const SH9& sh, glm::dvec3 dir_cube_frame) {
  const double len = glm::length(dir_cube_frame);
  if (!(len > 0.0) || !std::isfinite(len)) return sh[0] * shBasis(glm::dvec3(0.0, 0.0, 1.0))[0];
  const std::array<double, 9> y9 = shBasis(dir_cube_frame / len);
  glm::dvec3 e(0.0);
  for (size_t k = 0; k < 9; ++k) e += sh[k] * y9[k];
  return e;
}

}  // namespace gp
