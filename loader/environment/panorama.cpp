#include "environment/panorama.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <thread>
#include <vector>

#include "extension.h"
#include "image/image.h"
#include "image/srgb.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Beyond this many samples per axis a texel near a pole costs more than it gains: the
// panorama's rows there hold almost one colour each.
constexpr int kMaxSamplesPerAxis = 32;

// The panorama as linear RGB float, whatever its source format.
std::vector<float> linearRgb(const Image& img) {
  const size_t n = size_t(img.width) * size_t(img.height);
  std::vector<float> out(n * 3);
  const int ch = img.channels;
  // 8-bit panoramas (PNG, JPEG) are sRGB colour: filtered in linear light.
  float lut[256];
  for (int i = 0; i < 256; ++i) lut[i] = float(srgbToLinear(i / 255.0));
  for (size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      // Grey images repeat their one channel; alpha is not colour.
      const size_t src = p * size_t(ch) + size_t(ch < 3 ? 0 : c);
      out[3 * p + size_t(c)] = img.isFloat() ? img.pixelsf[src] : lut[img.pixels8[src]];
    }
  return out;
}

struct Panorama {
  int width = 0, height = 0;
  std::vector<float> rgb;

  // Bilinear between pixel centres: wraps around in u, clamps at the poles in v.
  glm::dvec3 sample(const glm::dvec3& d) const {
    const glm::dvec2 uv = panoramaCoordinates(d);
    const double x = uv.x * width - 0.5, y = std::clamp(uv.y * height - 0.5, 0.0, double(height - 1));
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    const int x0 = ((int(fx) % width) + width) % width, x1 = (x0 + 1) % width;
    const int y0 = int(fy), y1 = std::min(y0 + 1, height - 1);
    auto at = [&](int px, int py) {
      const float* p = &rgb[(size_t(py) * size_t(width) + size_t(px)) * 3];
      return glm::dvec3(p[0], p[1], p[2]);
    };
    return glm::mix(glm::mix(at(x0, y0), at(x1, y0), ax), glm::mix(at(x0, y1), at(x1, y1), ax), ay);
  }
};

}  // namespace

void forEachFace(const std::function<void(int)>& task) {
  const int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, 6);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (int f = t; f < 6; f += threads) task(f);
    });
  for (int f = 0; f < 6; f += threads) task(f);
  for (auto& th : pool) th.join();
}

glm::dvec3 panoramaDirection(double u, double v) {
  const double phi = 2.0 * kPi * (u - 0.5);  // longitude: 0 at -Z, +pi/2 at +X
  const double lat = kPi * (0.5 - v);  // latitude: +pi/2 at the top row
  return {std::sin(phi) * std::cos(lat), std::sin(lat), -std::cos(phi) * std::cos(lat)};
}

glm::dvec2 panoramaCoordinates(const glm::dvec3& d) {
  double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * kPi);
  if (u >= 1.0) u -= 1.0;
  const double v = 0.5 - std::asin(std::clamp(d.y, -1.0, 1.0)) / kPi;
  return {u, v};
}

glm::dvec3 cubeFaceDirection(int face, double sc, double tc) {
  // The inverse of the face selection table of the OpenGL specification (8.13).
  switch (face) {
    case 0: return {1.0, -tc, -sc};
    case 1: return {-1.0, -tc, sc};
    case 2: return {sc, 1.0, tc};
    case 3: return {sc, -1.0, -tc};
    case 4: return {sc, -tc, 1.0};
    default: return {-sc, -tc, -1.0};
  }
}

bool isPanoramaPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".hdr" || ext == ".exr" || ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

bool panoramaToCube(const Image& image, int face_size, const std::string& what,
                    std::array<Image, 6>* faces, std::string* err) {
  if (image.width <= 0 || image.width != 2 * image.height) {
    *err = what + ": a panorama must be 2:1 equirectangular; this image is " + std::to_string(image.width) +
           "x" + std::to_string(image.height);
    return false;
  }
  if (face_size < 1) {
    *err = what + ": the cube face size must be at least 1";
    return false;
  }
  Panorama pano{image.width, image.height, linearRgb(image)};
  const int n = face_size;
  const double texel = 2.0 / n;
  const double pixel_v = kPi / pano.height, pixel_u = 2.0 * kPi / pano.width;
  // One face per task: faces are independent, and six split well over a few cores.
  auto face_task = [&](int f) {
    Image& out = (*faces)[size_t(f)];
    out = Image();
    out.width = out.height = n;
    out.channels = 3;
    out.pixelsf.assign(size_t(n) * size_t(n) * 3, 0.0f);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double sc = -1.0 + (x + 0.5) * texel, tc = -1.0 + (y + 0.5) * texel;
        const double r2 = 1.0 + sc * sc + tc * tc;
        // Enough samples that their spacing does not exceed the panorama's pixel spacing
        // where this texel lies: no aliasing where many panorama columns meet at a pole.
        const glm::dvec3 centre = glm::normalize(cubeFaceDirection(f, sc, tc));
        const double cos_lat = std::sqrt(std::max(0.0, 1.0 - centre.y * centre.y));
        const double angle = texel / r2;
        const double spacing = std::min(pixel_v, std::max(pixel_u * cos_lat, 1e-9));
        const int k = std::clamp(int(std::ceil(angle / spacing)), 2, kMaxSamplesPerAxis);
        glm::dvec3 sum(0.0);
        double weight = 0.0;
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) {
            const double a = sc + ((i + 0.5) / k - 0.5) * texel, b = tc + ((j + 0.5) / k - 0.5) * texel;
            // The solid angle of a face patch at (a, b) is da db / (1 + a^2 + b^2)^(3/2).
            const double q = 1.0 + a * a + b * b;
            const double w = 1.0 / (q * std::sqrt(q));
            const glm::dvec3 c = glm::normalize(cubeFaceDirection(f, a, b));
            // The lookup rule reads world d at GL coordinate (-d.x, d.y, d.z).
            sum += w * pano.sample(glm::dvec3(-c.x, c.y, c.z));
            weight += w;
          }
        float* p = &out.pixelsf[(size_t(y) * size_t(n) + size_t(x)) * 3];
        for (int c = 0; c < 3; ++c) p[c] = float(sum[c] / weight);
      }
  };
  forEachFace(face_task);
  return true;
}

bool loadPanoramaEnvironment(const std::string& path, int face_size, Environment* env,
                             std::string* err) {
  Image image;
  if (!readImageFile(path, &image, err)) return false;
  const int size = face_size > 0 ? face_size : std::max(1, image.width / 4);
  if (!panoramaToCube(image, size, path, &env->faces, err)) return false;
  env->source = path;
  return true;
}

}  // namespace gp
