#include "cpu_renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <thread>

#include "environment/brdf.h"
#include "plan/environment_prep.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;

double srgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double linearToSrgb(double c) {
  return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

const std::array<double, 256>& srgbTable() {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> t{};
    for (int i = 0; i < 256; ++i) t[size_t(i)] = srgbToLinear(i / 255.0);
    return t;
  }();
  return table;
}

// An image as linear RGB doubles, for bilinear filtering in linear light.
struct LinearImage {
  int width = 0, height = 0;
  std::vector<glm::dvec3> texels;
  const glm::dvec3& at(int x, int y) const { return texels[size_t(y) * size_t(width) + size_t(x)]; }
};

LinearImage toLinear(const Image& img, bool decode_srgb) {
  LinearImage out;
  out.width = img.width;
  out.height = img.height;
  out.texels.resize(size_t(img.width) * size_t(img.height));
  const auto& lut = srgbTable();
  const size_t ch = size_t(img.channels);
  for (size_t i = 0; i < out.texels.size(); ++i) {
    glm::dvec3 c;
    for (int k = 0; k < 3; ++k) {
      // Grey images repeat their one channel, as the GL path's swizzle does.
      const size_t src = i * ch + std::min(size_t(k), ch >= 3 ? size_t(k) : size_t(0));
      if (img.isFloat()) c[k] = img.pixelsf[src];
      else c[k] = decode_srgb ? lut[img.pixels8[src]] : img.pixels8[src] / 255.0;
    }
    out.texels[i] = c;
  }
  return out;
}

int wrapCoord(int i, int n, int mode) {
  switch (mode) {
    case 0x812F:  // CLAMP_TO_EDGE
      return std::clamp(i, 0, n - 1);
    case 0x8370: {  // MIRRORED_REPEAT
      const int period = 2 * n;
      int m = ((i % period) + period) % period;
      return m < n ? m : period - 1 - m;
    }
    default:  // REPEAT
      return ((i % n) + n) % n;
  }
}

// Bilinear filtering of texel centres at (u, v) in [0, 1] texture space, top row first.
glm::dvec3 bilinear(const LinearImage& img, double u, double v, int wrap_s, int wrap_t) {
  const double x = u * img.width - 0.5, y = v * img.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  const int x0 = int(fx), y0 = int(fy);
  const int xa = wrapCoord(x0, img.width, wrap_s), xb = wrapCoord(x0 + 1, img.width, wrap_s);
  const int ya = wrapCoord(y0, img.height, wrap_t), yb = wrapCoord(y0 + 1, img.height, wrap_t);
  return (img.at(xa, ya) * (1.0 - ax) + img.at(xb, ya) * ax) * (1.0 - ay) +
         (img.at(xa, yb) * (1.0 - ax) + img.at(xb, yb) * ax) * ay;
}

// OpenGL 4.5 core, table 8.19: the major axis picks the face, (sc, tc, ma) give (s, t).
void cubeFace(const glm::dvec3& c, int* face, double* s, double* t) {
  const double ax = std::abs(c.x), ay = std::abs(c.y), az = std::abs(c.z);
  double sc, tc, ma;
  if (ax >= ay && ax >= az) {
    *face = c.x >= 0 ? 0 : 1;
    sc = c.x >= 0 ? -c.z : c.z;
    tc = -c.y;
    ma = ax;
  } else if (ay >= az) {
    *face = c.y >= 0 ? 2 : 3;
    sc = c.x;
    tc = c.y >= 0 ? c.z : -c.z;
    ma = ay;
  } else {
    *face = c.z >= 0 ? 4 : 5;
    sc = c.z >= 0 ? c.x : -c.x;
    tc = -c.y;
    ma = az;
  }
  *s = 0.5 * (sc / ma + 1.0);
  *t = 0.5 * (tc / ma + 1.0);
}

// The worksheet's rotate_to_normal (spec/worksheet.md Part 4) in double.
glm::dvec3 rotateToNormal(const glm::dvec3& n, const glm::dvec3& v) {
  const double sgn_nz = (n.z + 1.0e-12) > 0.0 ? 1.0 : (n.z + 1.0e-12) < 0.0 ? -1.0
                                                                            : 0.0;
  const double a = -1.0 / (1.0 + std::abs(n.z));
  const double b = n.x * n.y * a;
  return glm::dvec3(1.0 + n.x * n.x * a, b, -sgn_nz * n.x) * v.x +
         glm::dvec3(sgn_nz * b, sgn_nz * (1.0 + n.y * n.y * a), -n.y) * v.y + n * v.z;
}

// Khronos PBR Neutral (shaders/preview.frag, pbrNeutral) in double.
glm::dvec3 pbrNeutral(glm::dvec3 color) {
  const double start_compression = 0.8 - 0.04;
  const double desaturation = 0.15;
  const double x = std::min({color.x, color.y, color.z});
  const double offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
  color -= offset;
  const double peak = std::max({color.x, color.y, color.z});
  if (peak < start_compression) return color;
  const double d = 1.0 - start_compression;
  const double new_peak = 1.0 - d * d / (peak + d - start_compression);
  color *= new_peak / peak;
  const double g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
  return glm::mix(color, glm::dvec3(new_peak), g);
}

// Everything a ray needs, prepared once per image.
struct RefShading {
  const Scene* scene = nullptr;
  int part = 4;
  double exposure_scale = 1.0;  // --exposure: 2^EV
  ToneMap tone_map = ToneMap::None;  // --tonemap
  glm::dvec3 background_linear{0.0};  // the clear colour, decoded
  bool transparent = false;
  bool env_background = false;  // misses show the environment
  std::array<LinearImage, 6> faces;  // linear cube faces (EnvKind::Cube)
  glm::dmat3 env_rotation_t{1.0};  // cube: transpose(R(q)) * Ry(--env-rotate)
  glm::dmat3 builtin_rotation_t{1.0};  // built-in sky: transpose(Ry(--env-rotate))
  double env_intensity = 1.0;
  glm::dvec3 base_factor{1.0};
  bool has_base_map = false;
  LinearImage base_map;
  Sampler base_sampler;
  TangentFrame frame = TangentFrame::None;
  LinearImage normal_map;
  Sampler normal_sampler;
  double normal_scale = 1.0;
  glm::dmat4 world{1.0}, world_inv{1.0};
  glm::dvec3 center_object{0.0};
  // --shading pbr (pbrShaded): the metallic-roughness integral with spp samples per ray.
  bool pbr = false;
  double metallic = 1.0, roughness = 1.0;
  glm::dvec3 emissive{0.0};  // emissiveFactor x KHR_materials_emissive_strength
  bool unlit = false;
  int spp = kDefaultPbrSpp;
};

template <class Radiance>
glm::dvec3 integratePbrT(const Radiance& radiance, const glm::dvec3& n, glm::dvec3 v, const PbrPoint& m,
                         int spp, uint64_t seed);

glm::dvec3 environmentOf(const RefShading& sh, const glm::dvec3& d) {
  const Scene& scene = *sh.scene;
  if (scene.env_kind == EnvKind::Cube && scene.environment) {
    const glm::dvec3 c = sh.env_rotation_t * glm::dvec3(-d.x, d.y, d.z);
    int f = 0;
    double s = 0, t = 0;
    cubeFace(c, &f, &s, &t);
    const int clamp = 0x812F;
    return sh.env_intensity * bilinear(sh.faces[size_t(f)], s, t, clamp, clamp);
  }
  if (scene.env_kind == EnvKind::BuiltIn) return builtinEnvironmentReference(glm::normalize(sh.builtin_rotation_t * d));
  return sh.background_linear;
}

// The shader's last steps before its sRGB encode (shaders/preview.frag, main): exposure,
// then the tone curve. The clamp of the encode follows per ray in renderReference.
glm::dvec3 finish(const RefShading& sh, glm::dvec3 c) {
  c *= sh.exposure_scale;
  if (sh.tone_map == ToneMap::Neutral) return pbrNeutral(c);
  if (sh.tone_map == ToneMap::Clamp) return glm::clamp(c, 0.0, 1.0);
  return c;
}

glm::dvec3 shadeRay(const RefShading& sh, const SphereFit& sphere, const glm::dvec3& origin, const glm::dvec3& dir,
                    uint64_t seed, bool* hit);

// Linear colour of one ray and whether it hit the sphere: what the shader writes before its
// encode, or the clear colour as is where no shader runs (a miss without the background pass).
glm::dvec3 traceRay(const RefShading& sh, const SphereFit& sphere, const glm::dvec3& origin, const glm::dvec3& dir,
                    uint64_t seed, bool* hit) {
  const glm::dvec3 c = shadeRay(sh, sphere, origin, dir, seed, hit);
  return *hit || sh.env_background ? finish(sh, c) : c;
}

glm::dvec3 shadeRay(const RefShading& sh, const SphereFit& sphere, const glm::dvec3& origin,
                    const glm::dvec3& dir, uint64_t seed, bool* hit) {
  const glm::dvec3 oc = origin - sphere.center;
  const double b = glm::dot(oc, dir);
  const double c = glm::dot(oc, oc) - sphere.radius * sphere.radius;
  const double disc = b * b - c;
  // Back faces are culled on the GL path: an eye inside the sphere sees no sphere.
  const double t = disc >= 0.0 ? -b - std::sqrt(disc) : -1.0;
  *hit = t > 0.0;
  if (!*hit) return sh.env_background ? environmentOf(sh, dir) : sh.background_linear;
  const glm::dvec3 p = origin + t * dir;
  glm::dvec3 n = (p - sphere.center) / sphere.radius;
  if (sh.part <= 2) return environmentOf(sh, n);
  glm::dvec3 base = sh.base_factor;
  if (sh.frame != TangentFrame::None || sh.has_base_map) {
    // The samples' spherical mapping of the object-space direction (samples/README.md).
    const glm::dvec3 q = glm::normalize(glm::dvec3(sh.world_inv * glm::dvec4(p, 1.0)) - sh.center_object);
    const double u = 0.5 + std::atan2(q.x, q.z) / (2.0 * kPi);
    const double v = std::acos(std::clamp(q.y, -1.0, 1.0)) / kPi;
    if (sh.has_base_map)
      base *= bilinear(sh.base_map, u, v, sh.base_sampler.wrap_s, sh.base_sampler.wrap_t);
    if (sh.frame != TangentFrame::None) {
      glm::dvec3 tn = bilinear(sh.normal_map, u, v, sh.normal_sampler.wrap_s, sh.normal_sampler.wrap_t) * 2.0 - 1.0;
      tn = glm::normalize(glm::dvec3(tn.x * sh.normal_scale, tn.y * sh.normal_scale, tn.z));
      if (sh.frame == TangentFrame::Worksheet) {
        n = glm::normalize(rotateToNormal(n, tn));
      } else {
        // Exact +u tangent d p / d u and +y = image up (toward v = 0).
        glm::dvec3 tg = glm::dmat3(sh.world) * glm::dvec3(q.z, 0.0, -q.x);
        tg = glm::normalize(tg - n * glm::dot(n, tg));
        const glm::dvec3 bt = glm::cross(n, tg);
        n = glm::normalize(tg * tn.x + bt * tn.y + n * tn.z);
      }
    }
  }
  if (sh.pbr) {
    if (sh.unlit) return base;
    const PbrPoint m{base, sh.metallic, sh.roughness};
    return integratePbrT([&](const glm::dvec3& l) { return environmentOf(sh, l); }, n, -dir, m, sh.spp, seed) +
           sh.emissive;
  }
  const glm::dvec3 r = dir - 2.0 * glm::dot(dir, n) * n;
  return environmentOf(sh, r) * base;
}

}  // namespace

// ---------------------------------------------------------------- glTF metallic-roughness

namespace {

// splitmix64: a per-ray hash for the sample sets' offsets.
uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
double unitOf(uint64_t x) { return double(x >> 11) * (1.0 / 9007199254740992.0); }
double fract(double x) { return x - std::floor(x); }

// An orthonormal frame whose third axis is n (Duff et al. 2017).
void frameOf(const glm::dvec3& n, glm::dvec3* t, glm::dvec3* b) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double c = n.x * n.y * a;
  *t = glm::dvec3(1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x);
  *b = glm::dvec3(c, sign + n.y * n.y * a, -n.y);
}

double schlickWeight(double VdotH) {
  const double c = 1.0 - std::clamp(std::abs(VdotH), 0.0, 1.0);
  const double c2 = c * c;
  return c2 * c2 * c;
}

// The specular reflectance of the exact mixing at Schlick weight s: (1 - m) Fd + m Fm, with
// Fd = 0.04 + 0.96 s (fresnel_mix, ior 1.5) and Fm = baseColor + (1 - baseColor) s
// (conductor_fresnel).
glm::dvec3 specularFresnel(const PbrPoint& m, double s) {
  const glm::dvec3 fm = m.base_color + (glm::dvec3(1.0) - m.base_color) * s;
  return (1.0 - m.metallic) * (0.04 + 0.96 * s) + m.metallic * fm;
}

// The diffuse part of the exact mixing without 1 / pi: (1 - m) (1 - Fd) baseColor.
glm::dvec3 diffuseAlbedo(const PbrPoint& m, double s) {
  return (1.0 - m.metallic) * (1.0 - (0.04 + 0.96 * s)) * m.base_color;
}

template <class Radiance>
glm::dvec3 integratePbrT(const Radiance& radiance, const glm::dvec3& n, glm::dvec3 v, const PbrPoint& m,
                         int spp, uint64_t seed) {
  spp = std::max(spp, 1);
  const double alpha = m.roughness * m.roughness;
  const bool delta = alpha <= 0.0;
  const double NdotV = std::max(glm::dot(n, v), 1e-6);
  // A view below the horizon of a normal-mapped normal: the same view at grazing (n.v = 1e-6).
  if (glm::dot(n, v) < 1e-6) v = glm::normalize(v - n * (glm::dot(n, v) - 1e-6));
  int n_ggx = delta ? 0 : int(std::lround(spp * (1.0 + m.metallic) / 2.0));
  if (!delta) n_ggx = std::clamp(n_ggx, 1, spp);
  int n_cos = spp - n_ggx;
  if (m.metallic >= 1.0) n_cos = 0;
  glm::dvec3 t, b;
  frameOf(n, &t, &b);
  glm::dvec3 sum(0.0);
  if (delta) {
    // The mirror: D V (n.l) integrates to 1 over the delta at l = reflect(-v, n), v.h = n.v.
    const glm::dvec3 r = 2.0 * glm::dot(n, v) * n - v;
    sum += specularFresnel(m, schlickWeight(NdotV)) * radiance(r);
  }
  if (n_ggx + n_cos == 0) return sum;
  // f (n.l) L / (N_ggx p_ggx + N_cos p_cos) for one direction l (the balance heuristic).
  auto contribution = [&](const glm::dvec3& l) -> glm::dvec3 {
    const double NdotL = glm::dot(n, l);
    if (!(NdotL > 0.0)) return glm::dvec3(0.0);
    const glm::dvec3 h = glm::normalize(v + l);
    const double VdotH = glm::dot(v, h), NdotH = std::max(glm::dot(n, h), 0.0);
    const double s = schlickWeight(VdotH);
    glm::dvec3 f = diffuseAlbedo(m, s) * (1.0 / kPi);
    double p = n_cos * brdf::pdfCosine(NdotL);
    if (!delta) {
      f += specularFresnel(m, s) * (brdf::D_GGX(NdotH, alpha) * brdf::V_SmithGGXCorrelated(NdotV, NdotL, alpha));
      p += n_ggx * brdf::pdfGGXVisibleReflected(NdotV, NdotH, alpha);
    }
    if (!(p > 0.0)) return glm::dvec3(0.0);
    return f * (NdotL / p) * radiance(l);
  };
  const uint64_t h0 = mix64(seed), h1 = mix64(h0), h2 = mix64(h1), h3 = mix64(h2);
  const double g1 = unitOf(h0), g2 = unitOf(h1), c1 = unitOf(h2), c2 = unitOf(h3);
  const glm::dvec3 v_local(glm::dot(v, t), glm::dot(v, b), NdotV);
  for (int i = 0; i < n_ggx; ++i) {
    const glm::dvec3 hl = brdf::sampleGGXVisibleNormal(
        v_local, fract((i + 0.5) / n_ggx + g1), fract(brdf::radicalInverse(uint32_t(i)) + g2), alpha);
    const glm::dvec3 h = t * hl.x + b * hl.y + n * hl.z;
    const double VdotH = glm::dot(v, h);
    if (!(VdotH > 0.0)) continue;
    sum += contribution(2.0 * VdotH * h - v);
  }
  for (int i = 0; i < n_cos; ++i) {
    const glm::dvec3 ll = brdf::cosineSampleHemisphere(fract((i + 0.5) / n_cos + c1), fract(brdf::radicalInverse(uint32_t(i)) + c2));
    sum += contribution(t * ll.x + b * ll.y + n * ll.z);
  }
  return sum;
}

}  // namespace

glm::dvec3 pbrBrdf(const glm::dvec3& n, const glm::dvec3& v, const glm::dvec3& l, const PbrPoint& m) {
  const double NdotL = glm::dot(n, l), NdotV = glm::dot(n, v);
  if (!(NdotL > 0.0) || !(NdotV > 0.0)) return glm::dvec3(0.0);
  const glm::dvec3 h = glm::normalize(v + l);
  const double s = schlickWeight(glm::dot(v, h));
  const double alpha = m.roughness * m.roughness;
  glm::dvec3 f = diffuseAlbedo(m, s) * (1.0 / kPi);
  if (alpha > 0.0)
    f += specularFresnel(m, s) * (brdf::D_GGX(std::max(glm::dot(n, h), 0.0), alpha) * brdf::V_SmithGGXCorrelated(NdotV, NdotL, alpha));
  return f;
}

glm::dvec3 integratePbr(const std::function<glm::dvec3(const glm::dvec3&)>& radiance, const glm::dvec3& n,
                        const glm::dvec3& v, const PbrPoint& m, int spp, uint64_t seed) {
  return integratePbrT(radiance, n, v, m, spp, seed);
}

glm::dvec3 builtinEnvironmentReference(const glm::dvec3& d) { return builtinSkyOf(d); }

glm::dvec3 sampleCubeReference(const Environment& env, const glm::dvec3& c) {
  int f = 0;
  double s = 0, t = 0;
  cubeFace(c, &f, &s, &t);
  const Image& img = env.faces[size_t(f)];
  const LinearImage lin = toLinear(img, !img.isFloat());
  return bilinear(lin, s, t, 0x812F, 0x812F);
}

glm::dvec3 environmentReference(const Scene& scene, const glm::dvec3& d, const glm::dvec3& background_linear) {
  if (scene.env_kind == EnvKind::Cube && scene.environment) {
    const Environment& env = *scene.environment;
    const glm::dmat3 rt = glm::transpose(glm::mat3_cast(env.rotation));
    return double(env.intensity) * sampleCubeReference(env, rt * glm::dvec3(-d.x, d.y, d.z));
  }
  if (scene.env_kind == EnvKind::BuiltIn) return builtinEnvironmentReference(glm::normalize(d));
  return background_linear;
}

namespace {

// Solves the 4 x 4 system m x = b by Gaussian elimination with partial pivoting. False when
// a pivot is below `tiny` (the points do not fix a sphere: coplanar, collinear, too few).
bool solve4(std::array<std::array<double, 5>, 4> m, double tiny, std::array<double, 4>* x) {
  for (int c = 0; c < 4; ++c) {
    int best = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(m[size_t(r)][size_t(c)]) > std::abs(m[size_t(best)][size_t(c)])) best = r;
    if (!(std::abs(m[size_t(best)][size_t(c)]) > tiny)) return false;
    std::swap(m[size_t(c)], m[size_t(best)]);
    for (int r = c + 1; r < 4; ++r) {
      const double f = m[size_t(r)][size_t(c)] / m[size_t(c)][size_t(c)];
      for (int k = c; k < 5; ++k) m[size_t(r)][size_t(k)] -= f * m[size_t(c)][size_t(k)];
    }
  }
  for (int r = 3; r >= 0; --r) {
    double v = m[size_t(r)][4];
    for (int k = r + 1; k < 4; ++k) v -= m[size_t(r)][size_t(k)] * (*x)[size_t(k)];
    (*x)[size_t(r)] = v / m[size_t(r)][size_t(r)];
  }
  return true;
}

// The solid angle of triangle (a, b, c) seen from the origin, signed by its winding
// (Van Oosterom and Strackee, 1983).
double solidAngle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  const double num = glm::dot(a, glm::cross(b, c));
  const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
  return 2.0 * std::atan2(num, den);
}

}  // namespace

bool fitSphere(const Scene& scene, double tolerance, SphereFit* out, std::string* err) {
  std::vector<std::array<double, 3>> points;
  std::vector<glm::dvec3> corners;  // every triangle's world-space corners, three by three
  const Primitive* first = nullptr;
  SphereFit fit;
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const MeshInstance& inst = scene.instances[i];
    const Mesh& mesh = scene.meshes[size_t(inst.mesh)];
    for (size_t k = 0; k < mesh.primitives.size(); ++k) {
      const Primitive& prim = mesh.primitives[k];
      if (prim.indices.empty()) continue;
      if (!first) {
        first = &prim;
        fit.mesh_instance = int(i);
        fit.primitive = int(k);
      } else if (prim.material != first->material ||
                 scene.instances[size_t(fit.mesh_instance)].world != inst.world) {
        *err = scene.file + ": " + prim.path +
               ": the reference renderer draws one sphere with one material and one transform";
        return false;
      }
      for (uint32_t idx : prim.indices) {
        const glm::dvec3 w(inst.world * glm::dvec4(glm::dvec3(prim.positions[idx]), 1.0));
        points.push_back({w.x, w.y, w.z});
        corners.push_back(w);
      }
    }
  }
  if (points.empty()) {
    *err = scene.file + ": the scene has no triangles, so no sphere for the reference renderer";
    return false;
  }
  auto notASphere = [&](const std::string& why) {
    *err = scene.file + ": " + first->path + ": the geometry is not a sphere (" + why +
           "); the reference renderer draws spheres only";
    return false;
  };
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  // The centre: a least-squares sphere through the distinct positions, |p|^2 = 2 c.p + e with
  // e = r^2 - |c|^2, not their centroid: a generator that repeats each pole vertex once per
  // segment (each with its own float rounding) or crowds vertices anywhere moves a centroid,
  // not a fitted sphere. Solved about the bounding-box centre in units of its half extent.
  glm::dvec3 lo(points[0][0], points[0][1], points[0][2]), hi = lo;
  for (const auto& p : points) {
    lo = glm::min(lo, glm::dvec3(p[0], p[1], p[2]));
    hi = glm::max(hi, glm::dvec3(p[0], p[1], p[2]));
  }
  const glm::dvec3 origin = 0.5 * (lo + hi);
  const double half = 0.5 * std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  std::array<std::array<double, 5>, 4> normal{};
  for (const auto& p : points) {
    const glm::dvec3 q = (glm::dvec3(p[0], p[1], p[2]) - origin) / std::max(half, 1e-300);
    const std::array<double, 4> row = {2.0 * q.x, 2.0 * q.y, 2.0 * q.z, 1.0};
    const double rhs = glm::dot(q, q);
    for (size_t r = 0; r < 4; ++r) {
      for (size_t c = 0; c < 4; ++c) normal[r][c] += row[r] * row[c];
      normal[r][4] += row[r] * rhs;
    }
  }
  std::array<double, 4> x{};
  if (points.size() < 4 || !(half > 0.0) || !solve4(normal, 1e-9 * double(points.size()), &x))
    return notASphere("its vertices do not span a sphere");
  fit.center = origin + half * glm::dvec3(x[0], x[1], x[2]);
  double mean = 0.0;
  for (const auto& p : points) mean += glm::distance(glm::dvec3(p[0], p[1], p[2]), fit.center);
  fit.radius = mean / double(points.size());
  for (const auto& p : points)
    fit.max_deviation = std::max(fit.max_deviation,
                                 std::abs(glm::distance(glm::dvec3(p[0], p[1], p[2]), fit.center) - fit.radius));
  if (!(fit.radius > 0.0) || !(fit.max_deviation <= tolerance * fit.radius)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.3g", fit.max_deviation / std::max(fit.radius, 1e-300));
    return notASphere(std::string("a vertex is off by ") + buf + " of the radius from the fitted sphere");
  }
  // The whole sphere: seen from the centre, the triangles cover every direction once. A
  // closed surface around the centre sums to 4 pi whatever its tessellation; a hemisphere or
  // a cap, whose vertices lie on a sphere too, covers less.
  double signed_sum = 0.0, unsigned_sum = 0.0;
  for (size_t t = 0; t + 2 < corners.size(); t += 3) {
    const double a = solidAngle(corners[t] - fit.center, corners[t + 1] - fit.center, corners[t + 2] - fit.center);
    signed_sum += a;
    unsigned_sum += std::abs(a);
  }
  const double full = 4.0 * kPi;
  if (std::abs(unsigned_sum - full) > 1e-3 * full || std::abs(std::abs(signed_sum) - full) > 1e-3 * full) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * std::abs(signed_sum) / full);
    return notASphere(std::string("its triangles close ") + buf +
                      " of the sphere around the fitted centre, not all of it once");
  }
  // Radial normals too: a box's corners are equidistant from its centre, its normals are not.
  for (const MeshInstance& inst : scene.instances) {
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(inst.world)));
    for (const Primitive& prim : scene.meshes[size_t(inst.mesh)].primitives)
      for (uint32_t idx : prim.indices) {
        if (idx >= prim.normals.size()) continue;
        const glm::dvec3 w(inst.world * glm::dvec4(glm::dvec3(prim.positions[idx]), 1.0));
        const glm::dvec3 n = glm::normalize(normal_matrix * glm::dvec3(prim.normals[idx]));
        if (glm::dot(n, glm::normalize(w - fit.center)) < 0.99) {
          *err = scene.file + ": " + prim.path +
                 ": the geometry is not a sphere (its normals are not radial); the reference "
                 "renderer draws spheres only";
          return false;
        }
      }
  }
  *out = fit;
  return true;
}

bool renderReference(const Scene& scene, const SphereFit& sphere, const RenderSettings& settings,
                     const CameraPose& pose, int width, int height, int ssaa, ReferenceImage* out,
                     std::string* err) {
  if (settings.roughness) {
    *err = scene.file + ": --roughness: the reference renderer does not model rough metals";
    return false;
  }
  RefShading sh;
  sh.scene = &scene;
  sh.part = settings.part;
  sh.exposure_scale = std::exp2(double(settings.exposure));
  sh.tone_map = settings.tone_map;
  // --env-rotate: the environment turned by Ry about +Y, read at transpose(Ry) * d (the GL
  // path's cubeLookupMatrix, in double).
  const double a = settings.env_rotate_deg * kPi / 180.0;
  const glm::dmat3 ry(std::cos(a), 0.0, -std::sin(a), 0.0, 1.0, 0.0, std::sin(a), 0.0, std::cos(a));
  sh.builtin_rotation_t = glm::transpose(ry);
  const Background& bg = settings.background;
  sh.transparent = bg.mode == BackgroundMode::Transparent;
  const glm::dvec3 clear = bg.mode == BackgroundMode::Color ? glm::dvec3(bg.color) : glm::dvec3(0.0);
  sh.background_linear = glm::dvec3(srgbToLinear(clear.x), srgbToLinear(clear.y), srgbToLinear(clear.z));
  sh.env_background = bg.mode == BackgroundMode::Env && scene.env_kind != EnvKind::None;
  if (scene.env_kind == EnvKind::Cube && scene.environment) {
    for (size_t f = 0; f < 6; ++f) {
      const Image& face = scene.environment->faces[f];
      sh.faces[f] = toLinear(face, !face.isFloat());
    }
    sh.env_rotation_t = glm::transpose(glm::mat3_cast(scene.environment->rotation)) * ry;
    sh.env_intensity = scene.environment->intensity;
  }
  const MeshInstance& inst = scene.instances[size_t(sphere.mesh_instance)];
  const Primitive& prim = scene.meshes[size_t(inst.mesh)].primitives[size_t(sphere.primitive)];
  const Material* mat = prim.material >= 0 ? &scene.materials[size_t(prim.material)] : nullptr;
  sh.world = inst.world;
  sh.world_inv = glm::inverse(inst.world);
  sh.center_object = glm::dvec3(sh.world_inv * glm::dvec4(sphere.center, 1.0));
  if (settings.part >= 3 && mat) {
    sh.base_factor = glm::dvec3(mat->base_color_factor);
    // The same rule as the GL path: textures need TEXCOORD_0 on the mesh.
    if (mat->base_color_texture.present() && prim.hasTexcoords()) {
      const Image& img = scene.images[size_t(mat->base_color_texture.image)];
      if (img.width == 0) {
        *err = scene.file + ": the base colour image is not decoded";
        return false;
      }
      sh.has_base_map = true;
      sh.base_map = toLinear(img, !img.isFloat());
      sh.base_sampler = mat->base_color_texture.sampler;
    }
  }
  // --shading: per material, the same rule as the GL path (pbrShaded).
  sh.pbr = pbrShaded(mat, settings.shading, settings.part);
  if (settings.spp > 0 && !sh.pbr) {
    *err = scene.file + ": --spp: the reference integrates the environment for --shading pbr only, and " +
           (mat ? "materials[" + std::to_string(prim.material) + "]" : std::string("the default material")) +
           " is drawn with the worksheet path here (see --shading)";
    return false;
  }
  if (sh.pbr) {
    const Material def;  // glTF's default material: metallic 1, roughness 1
    const Material& m = mat ? *mat : def;
    const std::string where = mat ? "materials[" + std::to_string(prim.material) + "]" : "the default material";
    auto refuse = [&](const std::string& what) {
      *err = scene.file + ": " + what + ": the reference renderer does not model it for --shading pbr";
      return false;
    };
    if (m.metallic_roughness_texture.present())
      return refuse(where + ".pbrMetallicRoughness.metallicRoughnessTexture");
    if (m.occlusion_texture.present()) return refuse(where + ".occlusionTexture");
    if (m.emissive_texture.present()) return refuse(where + ".emissiveTexture");
    if (prim.hasColors()) return refuse(prim.path + ".attributes.COLOR_0");
    sh.base_factor = glm::dvec3(m.base_color_factor);
    sh.metallic = std::clamp(double(m.metallic_factor), 0.0, 1.0);
    sh.roughness = std::clamp(double(m.roughness_factor), 0.0, 1.0);
    sh.emissive = glm::dvec3(m.emissive_factor) * double(m.emissive_strength);
    sh.unlit = m.unlit;
    sh.spp = settings.spp > 0 ? settings.spp : kDefaultPbrSpp;
  }
  if (settings.part >= 4) {
    sh.frame = tangentFrameFor(prim, mat, settings.tangent_frame);
    if (sh.frame == TangentFrame::Gltf) {
      *err = scene.file + ": " + prim.path +
             ".attributes.TANGENT: the reference renderer computes the worksheet and uv tangent "
             "frames only (try --tangent-frame worksheet or uv)";
      return false;
    }
    if (sh.frame != TangentFrame::None) {
      const Image& img = scene.images[size_t(mat->normal_texture.image)];
      if (img.width == 0) {
        *err = scene.file + ": the normal map is not decoded";
        return false;
      }
      sh.normal_map = toLinear(img, false);
      sh.normal_sampler = mat->normal_texture.sampler;
      sh.normal_scale = mat->normal_scale;
    }
  }

  const CameraMatrices cam = cameraMatrices(pose, width, height, true);
  const bool ortho = pose.camera.type == Camera::Type::Orthographic;
  const glm::dmat4 proj_inv = glm::inverse(cam.proj);
  const int k = std::max(ssaa, 1);
  out->width = width;
  out->height = height;
  out->rgba.assign(size_t(width) * size_t(height) * 4, 0);
  out->coverage.assign(size_t(width) * size_t(height), 0);
  // Rows in parallel (the pbr integral is costly); each ray's samples depend only on its pixel
  // and sub-pixel index, so the image does not depend on the thread count.
  std::atomic<int> next_row{0};
  auto rows = [&] {
    for (int y = next_row++; y < height; y = next_row++)
      for (int x = 0; x < width; ++x) {
        glm::dvec3 sum(0.0);
        int hits = 0;
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) {
            const double sx = x + (i + 0.5) / k, sy = y + (j + 0.5) / k;
            const glm::dvec4 clip(2.0 * sx / width - 1.0, 1.0 - 2.0 * sy / height, 0.5, 1.0);
            glm::dvec4 t = cam.mtex * clip;
            glm::dvec3 dir = glm::normalize(t.w < 0.0 ? -glm::dvec3(t) : glm::dvec3(t));
            glm::dvec3 origin = cam.eye;
            if (ortho) {
              // From the near plane (clip z = 1 with reversed-Z), along the forward axis.
              glm::dvec4 c = proj_inv * glm::dvec4(clip.x, clip.y, 1.0, 1.0);
              origin = glm::dvec3(pose.world * glm::dvec4(glm::dvec3(c) / c.w, 1.0));
            }
            bool hit = false;
            const uint64_t seed = ((uint64_t(y) * uint64_t(width) + uint64_t(x)) * uint64_t(k * k)) + uint64_t(j * k + i);
            const glm::dvec3 c = traceRay(sh, sphere, origin, dir, seed, &hit);
            // Clamped per ray, as the GL path clamps every sample before its sRGB encode.
            if (hit || !sh.transparent) sum += glm::clamp(c, 0.0, 1.0);
            hits += hit;
          }
        const size_t p = size_t(y) * size_t(width) + size_t(x);
        const int samples = k * k;
        const int counted = sh.transparent ? hits : samples;
        uint8_t* o = &out->rgba[p * 4];
        for (int c = 0; c < 3; ++c)
          o[c] = counted ? uint8_t(std::lround(linearToSrgb(sum[c] / counted) * 255.0)) : 0;
        o[3] = sh.transparent ? uint8_t(std::lround(255.0 * hits / samples)) : 255;
        out->coverage[p] = uint8_t(std::lround(255.0 * hits / samples));
      }
  };
  const int threads = sh.pbr ? int(std::clamp(std::thread::hardware_concurrency(), 1u, 64u)) : 1;
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(rows);
  rows();
  for (std::thread& th : pool) th.join();
  return true;
}

}  // namespace gp
