#include "environment/prefilter.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <istream>
#include <ostream>

#include "cache_file.h"
#include "environment/brdf.h"
#include "environment/panorama.h"
#include "image/srgb.h"

namespace gp {
namespace fs = std::filesystem;
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr char kMagic[8] = {'G', 'P', 'P', 'F', 'L', 'T', '1', '\n'};

// A cube map as linear float RGB faces in GL slots, for sampling on the CPU.
struct Cube {
  int size = 0;
  std::array<std::vector<float>, 6> rgb;

  glm::vec3 texel(int f, int x, int y) const {
    const float* p = &rgb[size_t(f)][(size_t(y) * size_t(size) + size_t(x)) * 3];
    return {p[0], p[1], p[2]};
  }
  // Bilinear within the face that `c` (GL cube coordinates) selects, clamped at its edges.
  glm::vec3 sample(const glm::dvec3& c) const {
    const glm::dvec3 a = glm::abs(c);
    int f;
    double sc, tc, ma;
    if (a.x >= a.y && a.x >= a.z) {
      f = c.x > 0 ? 0 : 1, ma = a.x, sc = c.x > 0 ? -c.z : c.z, tc = -c.y;
    } else if (a.y >= a.z) {
      f = c.y > 0 ? 2 : 3, ma = a.y, sc = c.x, tc = c.y > 0 ? c.z : -c.z;
    } else {
      f = c.z > 0 ? 4 : 5, ma = a.z, sc = c.z > 0 ? c.x : -c.x, tc = -c.y;
    }
    const double x = std::clamp((sc / ma + 1.0) * 0.5 * size - 0.5, 0.0, double(size - 1));
    const double y = std::clamp((tc / ma + 1.0) * 0.5 * size - 0.5, 0.0, double(size - 1));
    const int x0 = int(x), y0 = int(y);
    const int x1 = std::min(x0 + 1, size - 1), y1 = std::min(y0 + 1, size - 1);
    const float ax = float(x - x0), ay = float(y - y0);
    return glm::mix(glm::mix(texel(f, x0, y0), texel(f, x1, y0), ax),
                    glm::mix(texel(f, x0, y1), texel(f, x1, y1), ax), ay);
  }
};

Cube linearCube(const std::array<Image, 6>& faces) {
  Cube cube;
  cube.size = faces[0].width;
  float lut[256];
  for (int i = 0; i < 256; ++i) lut[i] = srgbToLinear(float(i) / 255.0f);
  for (size_t f = 0; f < 6; ++f) {
    const Image& img = faces[f];
    const size_t n = size_t(img.width) * size_t(img.height);
    cube.rgb[f].resize(n * 3);
    for (size_t p = 0; p < n; ++p)
      for (int c = 0; c < 3; ++c) {
        const size_t src = p * size_t(img.channels) + size_t(std::min(c, img.channels - 1));
        cube.rgb[f][3 * p + size_t(c)] = img.isFloat() ? img.pixelsf[src] : lut[img.pixels8[src]];
      }
  }
  return cube;
}

// Each texel of the result averages a k x k grid of bilinear samples of its patch of `src`.
Cube resample(const Cube& src, int size) {
  Cube out;
  out.size = size;
  const int k = std::max(1, (src.size + size - 1) / size);
  const double texel = 2.0 / size;
  forEachFace([&](int f) {
    out.rgb[size_t(f)].resize(size_t(size) * size_t(size) * 3);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        glm::vec3 sum(0.0f);
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i)
            sum += src.sample(cubeFaceDirection(f, -1.0 + (x + (i + 0.5) / k) * texel,
                                                -1.0 + (y + (j + 0.5) / k) * texel));
        sum /= float(k * k);
        std::memcpy(&out.rgb[size_t(f)][(size_t(y) * size_t(size) + size_t(x)) * 3], &sum[0], sizeof sum);
      }
  });
  return out;
}

// The Hammersley set's second coordinate: the one definition in brdf.h.
using brdf::radicalInverse;

// One GGX level (Karis 2013, with N = V = R), importance-sampled from a box-filtered pyramid
// of the source at the level that matches each sample's solid angle (Krivanek and Colbert
// 2008), so that a modest sample count gives no fireflies.
Cube ggxLevel(const std::vector<Cube>& pyramid, int size, double roughness, int samples) {
  Cube out;
  out.size = size;
  const double alpha = roughness * roughness, a2 = alpha * alpha;
  const double texel_solid_angle = 4.0 * kPi / (6.0 * double(pyramid[0].size) * double(pyramid[0].size));
  struct Tap {
    glm::dvec3 h;
    double lod;
  };
  std::vector<Tap> taps;
  for (int s = 0; s < samples; ++s) {
    const double u = (s + 0.5) / samples, v = radicalInverse(uint32_t(s));
    const double phi = 2.0 * kPi * v;
    const double cos_t = std::sqrt((1.0 - u) / (1.0 + (a2 - 1.0) * u));
    const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
    const double d = (cos_t * cos_t * (a2 - 1.0) + 1.0);
    const double pdf = a2 / (kPi * d * d) / 4.0;  // D(h) (n.h) / (4 v.h) with n = v
    const double lod = std::max(0.0, 0.5 * std::log2(1.0 / (samples * pdf * texel_solid_angle)) + 1.0);
    taps.push_back({{sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t}, lod});
  }
  const int top = int(pyramid.size()) - 1;
  forEachFace([&](int f) {
    out.rgb[size_t(f)].resize(size_t(size) * size_t(size) * 3);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const glm::dvec3 n = glm::normalize(
            cubeFaceDirection(f, -1.0 + (x + 0.5) * 2.0 / size, -1.0 + (y + 0.5) * 2.0 / size));
        const glm::dvec3 up = std::abs(n.z) < 0.999 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
        const glm::dvec3 tx = glm::normalize(glm::cross(up, n)), ty = glm::cross(n, tx);
        glm::dvec3 sum(0.0);
        double weight = 0.0;
        for (const Tap& t : taps) {
          const glm::dvec3 h = tx * t.h.x + ty * t.h.y + n * t.h.z;
          const glm::dvec3 l = 2.0 * glm::dot(n, h) * h - n;
          const double n_l = glm::dot(n, l);
          if (n_l <= 0.0) continue;
          const double lod = std::min(t.lod, double(top));
          const int l0 = int(lod), l1 = std::min(l0 + 1, top);
          const glm::dvec3 c = glm::mix(glm::dvec3(pyramid[size_t(l0)].sample(l)),
                                        glm::dvec3(pyramid[size_t(l1)].sample(l)), lod - l0);
          sum += c * n_l;
          weight += n_l;
        }
        const glm::vec3 r = weight > 0.0 ? glm::vec3(sum / weight) : glm::vec3(0.0f);
        std::memcpy(&out.rgb[size_t(f)][(size_t(y) * size_t(size) + size_t(x)) * 3], &r[0], sizeof r);
      }
  });
  return out;
}

std::array<Image, 6> toFaces(Cube&& cube) {
  std::array<Image, 6> faces;
  for (size_t f = 0; f < 6; ++f) {
    faces[f].width = faces[f].height = cube.size;
    faces[f].channels = 3;
    faces[f].pixelsf = std::move(cube.rgb[f]);
  }
  return faces;
}

// The cache files' 64-bit key: each add() mixes its bytes into `h` as four lanes of 64-bit
// words, each word taken in by acc = rotl(acc + w * P2, 31) * P1 (xxHash64's round), the tail
// bytes one by one, then the lanes folded and the result avalanched. FNV-1a byte by byte,
// before, was one multiply chain a byte: about 2 ms for the nissibeach faces, twice for pbr
// (the prefiltered levels and the irradiance are keyed apart; docs/performance.md).
struct Hasher {
  static constexpr uint64_t P1 = 0x9E3779B185EBCA87ull, P2 = 0xC2B2AE3D27D4EB4Full, P3 = 0x165667B19E3779F9ull;
  uint64_t h = 0x27D4EB2F165667C5ull;
  static uint64_t rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
  static uint64_t round(uint64_t acc, uint64_t w) { return rotl(acc + w * P2, 31) * P1; }
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    uint64_t lane[4] = {h + P1 + P2, h + P2, h, h - P1};
    size_t i = 0;
    for (; i + 32 <= n; i += 32)
      for (size_t k = 0; k < 4; ++k) {
        uint64_t w;
        std::memcpy(&w, p + i + 8 * k, 8);
        lane[k] = round(lane[k], w);
      }
    uint64_t acc = rotl(lane[0], 1) + rotl(lane[1], 7) + rotl(lane[2], 12) + rotl(lane[3], 18) + uint64_t(n);
    for (; i < n; ++i) acc = rotl(acc ^ (uint64_t(p[i]) * P3), 11) * P1;
    acc ^= acc >> 33;
    acc *= P2;
    acc ^= acc >> 29;
    acc *= P3;
    acc ^= acc >> 32;
    h = acc;
  }
  void add(int v) { add(&v, sizeof v); }
};

std::vector<int> levelSizes(int size0, int levels) {
  std::vector<int> sizes;
  for (int i = 0; i < levels && (size0 >> i) >= 1; ++i) sizes.push_back(size0 >> i);
  return sizes;
}

bool readCache(const std::string& path, const std::vector<int>& sizes, std::vector<std::array<Image, 6>>* out) {
  std::vector<std::array<Image, 6>> levels(sizes.size());
  const bool ok = readCacheFile(path, kMagic, [&](std::istream& in) {
    int32_t count = 0;
    if (!in.read(reinterpret_cast<char*>(&count), 4) || count != int32_t(sizes.size())) return false;
    for (size_t i = 0; i < sizes.size(); ++i)
      for (auto& face : levels[i]) {
        face.width = face.height = sizes[i];
        face.channels = 3;
        face.pixelsf.resize(size_t(sizes[i]) * size_t(sizes[i]) * 3);
        if (!in.read(reinterpret_cast<char*>(face.pixelsf.data()), std::streamsize(face.pixelsf.size() * 4)))
          return false;
      }
    return true;
  });
  if (!ok) return false;
  *out = std::move(levels);
  return true;
}

bool writeCache(const std::string& path, const std::vector<std::array<Image, 6>>& levels) {
  return writeCacheFile(path, kMagic, [&](std::ostream& out) {
    const int32_t count = int32_t(levels.size());
    out.write(reinterpret_cast<const char*>(&count), 4);
    for (const auto& level : levels)
      for (const auto& face : level)
        out.write(reinterpret_cast<const char*>(face.pixelsf.data()), std::streamsize(face.pixelsf.size() * 4));
  });
}

}  // namespace

std::string defaultCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return (fs::path(xdg) / "gltf-preview").string();
  if (const char* home = std::getenv("HOME"); home && *home)
    return (fs::path(home) / ".cache" / "gltf-preview").string();
  return "";
}

std::array<Image, 6> resampleFaces(const std::array<Image, 6>& faces, int size) {
  return toFaces(resample(linearCube(faces), std::max(1, size)));
}

uint64_t prefilterHash(const Environment& env, const PrefilterOptions& o) {
  Hasher h;
  h.add(kMagic, sizeof kMagic);
  h.add(o.face_size);
  h.add(o.levels);
  h.add(o.samples);
  for (const Image& f : env.faces) {
    h.add(f.width);
    h.add(f.height);
    h.add(f.channels);
    h.add(int(f.isFloat()));
    if (f.isFloat()) h.add(f.pixelsf.data(), f.pixelsf.size() * sizeof(float));
    else h.add(f.pixels8.data(), f.pixels8.size());
  }
  return h.h;
}

void prefilterEnvironment(Environment* env, const PrefilterOptions& o, PrefilterInfo* info) {
  *info = PrefilterInfo();
  if (!env->rough_levels.empty()) return;
  const int size0 = std::max(1, std::min(o.face_size, env->faces[0].width));
  const std::vector<int> sizes = levelSizes(size0, std::max(1, o.levels));
  if (!o.cache_dir.empty()) {
    char name[64];
    std::snprintf(name, sizeof name, "prefilter-%016llx.bin", (unsigned long long)prefilterHash(*env, o));
    info->cache_file = (fs::path(o.cache_dir) / name).string();
    if (readCache(info->cache_file, sizes, &env->rough_levels)) {
      info->from_cache = true;
      return;
    }
  }
  info->computed = true;
  std::vector<Cube> pyramid;
  pyramid.push_back(resample(linearCube(env->faces), size0));
  while (pyramid.back().size > 1) pyramid.push_back(resample(pyramid.back(), pyramid.back().size / 2));
  std::vector<std::array<Image, 6>> levels;
  levels.push_back(toFaces(Cube(pyramid[0])));
  for (size_t i = 1; i < sizes.size(); ++i) {
    // Roughness spreads evenly over the levels, the last one fully rough.
    const double roughness = double(i) / double(sizes.size() - 1);
    levels.push_back(toFaces(ggxLevel(pyramid, sizes[i], roughness, o.samples)));
  }
  env->rough_levels = std::move(levels);
  if (!info->cache_file.empty() && !writeCache(info->cache_file, env->rough_levels)) info->cache_file.clear();
}

}  // namespace gp
