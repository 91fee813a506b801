// Numerics issue, items 1 and 2 on the CPU: a float32 port of the shader's rotate_to_normal
// (docs/numerics.md) and the UV tangent generator of loader/gltf/tangents.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "gltf/tangents.h"
#include "test_scenes.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kU = 1.0 / 16777216.0;  // 2^-24, the unit roundoff of float32

// GLSL sign(): -1, 0 or +1.
float glslSign(float x) { return x > 0.0f ? 1.0f : x < 0.0f ? -1.0f
                                                            : 0.0f; }

// The port of shaders/preview.frag's rotate_to_normal, float32 throughout. `worksheet_sign`
// selects the worksheet's sign(n.z + 1.0e-12) (the float literal: in double the sum is never
// 0), else the fix the shader uses, n.z >= 0 ? 1 : -1.
glm::vec3 rotateToNormal(glm::vec3 n, glm::vec3 v, bool worksheet_sign = false) {
  const float sgn_nz = worksheet_sign ? glslSign(n.z + 1.0e-12f) : (n.z >= 0.0f ? 1.0f : -1.0f);
  const float a = -1.0f / (1.0f + std::abs(n.z));
  const float b = n.x * n.y * a;
  return glm::vec3(1.0f + n.x * n.x * a, b, -sgn_nz * n.x) * v.x +
         glm::vec3(sgn_nz * b, sgn_nz * (1.0f + n.y * n.y * a), -n.y) * v.y + n * v.z;
}

// Orthonormality error of the frame (b1, b2, n) in units of u: the largest entry of
// |B^T B - I|, evaluated in double from the float columns.
double frameError(glm::vec3 n, bool worksheet_sign = false) {
  const glm::dvec3 b[3] = {glm::dvec3(rotateToNormal(n, {1, 0, 0}, worksheet_sign)),
                           glm::dvec3(rotateToNormal(n, {0, 1, 0}, worksheet_sign)),
                           glm::dvec3(rotateToNormal(n, {0, 0, 1}, worksheet_sign))};
  double e = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) e = std::max(e, std::abs(glm::dot(b[i], b[j]) - (i == j ? 1.0 : 0.0)));
  return e / kU;
}

// A unit normal rounded to float from a double direction (z, phi).
glm::vec3 unitNormal(double z, double phi) {
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return glm::vec3(glm::dvec3(r * std::cos(phi), r * std::sin(phi), z));
}

TEST(NumericsFrame, UniformNormalsGiveOrthonormalFrames) {
  std::mt19937_64 rng(20260513);
  std::uniform_real_distribution<double> uz(-1.0, 1.0), uphi(0.0, 2.0 * kPi);
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) worst = std::max(worst, frameError(unitNormal(uz(rng), uphi(rng))));
  std::printf("[numerics] rotate_to_normal, 1e6 uniform unit normals: max error %.2f u\n", worst);
  EXPECT_LE(worst, 8.0);
}

TEST(NumericsFrame, SouthCapIsAccurate) {
  // 1 + n.z in [6e-8, 1e-3]: where the original Frisvad basis (no sign branch) loses it all.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uh(6e-8, 1e-3), uphi(0.0, 2.0 * kPi);
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) worst = std::max(worst, frameError(unitNormal(-1.0 + uh(rng), uphi(rng))));
  std::printf("[numerics] rotate_to_normal, south cap 1 + n.z in [6e-8, 1e-3]: max error %.2f u\n", worst);
  EXPECT_LE(worst, 2.0);
}

TEST(NumericsFrame, TinyNegativeZDoesNotCollapse) {
  const float z = -1.0e-12f;
  // The collapse the fix removes: in float the worksheet's sum is exactly 0.
  ASSERT_EQ(z + 1.0e-12f, 0.0f);
  for (glm::vec3 n : {glm::vec3(1, 0, z), glm::vec3(-1, 0, z), glm::vec3(0, 1, z), glm::vec3(0.6f, 0.8f, z)}) {
    const double before = frameError(n, true), after = frameError(n, false);
    std::printf("[numerics] n = (%g, %g, -1e-12): error worksheet sign %.3g u, fixed %.2f u\n", n.x, n.y,
                before, after);
    EXPECT_LE(after, 2.0) << n.x << "," << n.y;
  }
  // At n = (+-1, 0, -1e-12) the worksheet's frame loses a whole axis: b1 = 0.
  EXPECT_EQ(glm::length(rotateToNormal({1, 0, z}, {1, 0, 0}, true)), 0.0f);
}

TEST(NumericsFrame, MapsZToNormalWithOrthonormalFrame) {
  for (glm::vec3 n : {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(0, -1, 0),
                      unitNormal(0.3, 1.0), unitNormal(-0.7, 4.0), unitNormal(-1e-12, 0.0)}) {
    const glm::vec3 m = rotateToNormal(n, {0, 0, 1});
    EXPECT_EQ(m, n);
    EXPECT_LE(frameError(n), 4.0) << n.x << "," << n.y << "," << n.z;
    // Right-handed at the north pole, as the worksheet's frame is: b1 x b2 = n.
    if (n.z > 0.0f) {
      const glm::vec3 c = glm::cross(rotateToNormal(n, {1, 0, 0}), rotateToNormal(n, {0, 1, 0}));
      EXPECT_NEAR(glm::length(c - n), 0.0f, 1e-6f);
    }
  }
}

using test::uvSphere;

// The sphere with u mirrored (u' = 1 - u): its UV tangent runs along -dP/dphi.
Primitive mirroredUvSphere(int seg, int rings) {
  Primitive p = uvSphere(seg, rings);
  for (glm::vec2& uv : p.texcoords0) uv.x = float(1.0 - double(uv.x));
  p.tangents.clear();  // the analytic ones follow the unmirrored u
  return p;
}

TEST(NumericsTangents, SphereTangentsFollowU) {
  const Primitive p = uvSphere(64, 32);
  const std::vector<glm::vec4> t = generateUvTangents(p);
  ASSERT_EQ(t.size(), p.positions.size());
  std::vector<bool> used(p.positions.size(), false);
  for (uint32_t i : p.indices) used[i] = true;
  double worst = 0.0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!used[i]) continue;  // the spare pole vertex of the last segment
    const glm::dvec3 n(p.normals[i]), tg(t[i]);
    EXPECT_NEAR(glm::length(tg), 1.0, 1e-6);
    EXPECT_NEAR(glm::dot(tg, n), 0.0, 1e-6);
    EXPECT_EQ(t[i].w, 1.0f);
    // dP/du of the sphere is (cos phi, 0, -sin phi); the bitangent cross(n, t) points up.
    const double phi = -kPi + 2.0 * kPi * double(p.texcoords0[i].x);
    worst = std::max(worst, glm::degrees(std::acos(std::min(1.0, glm::dot(tg, glm::dvec3(std::cos(phi), 0.0, -std::sin(phi)))))));
    if (std::abs(n.y) < 0.99) {
      EXPECT_GT(glm::cross(n, tg).y * t[i].w, 0.0);
    }
  }
  std::printf("[numerics] generated tangents vs analytic dP/du on a 64x32 sphere: max %.3f deg\n", worst);
  EXPECT_LE(worst, 3.0);
}

TEST(NumericsTangents, MirroredUvFlipsHandedness) {
  const Primitive p = mirroredUvSphere(32, 16);
  const std::vector<glm::vec4> t = generateUvTangents(p);
  std::vector<bool> used(p.positions.size(), false);
  for (uint32_t i : p.indices) used[i] = true;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!used[i]) continue;
    EXPECT_EQ(t[i].w, -1.0f) << i;
    // Mirrored in u: the tangent follows +u, which now runs along -dP/dphi.
    const glm::dvec3 bt = glm::cross(glm::dvec3(p.normals[i]), glm::dvec3(t[i])) * double(t[i].w);
    if (std::abs(p.normals[i].y) < 0.99f) {
      EXPECT_GT(bt.y, 0.0) << i;
    }
  }
}

TEST(NumericsTangents, DegenerateUvsGiveUnitPerpendiculars) {
  Primitive p = uvSphere(16, 8);
  for (auto& uv : p.texcoords0) uv = glm::vec2(0.25f, 0.5f);  // every UV triangle collapses
  const std::vector<glm::vec4> t = generateUvTangents(p);
  for (size_t i = 0; i < t.size(); ++i) {
    const glm::vec3 tg(t[i]);
    ASSERT_TRUE(std::isfinite(tg.x) && std::isfinite(tg.y) && std::isfinite(tg.z)) << i;
    EXPECT_NEAR(glm::length(tg), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(tg, p.normals[i]), 0.0f, 1e-5f);
  }
  // A zero normal and no texcoords.
  Primitive q;
  q.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  q.normals = {{0, 0, 0}, {0, 0, 1}, {0, 0, 1}};
  q.texcoords0 = {{0, 1}, {1, 1}, {0, 0}};
  q.indices = {0, 1, 2};
  const std::vector<glm::vec4> tq = generateUvTangents(q);
  ASSERT_EQ(tq.size(), 3u);
  for (const glm::vec4& v : tq) EXPECT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
  EXPECT_NEAR(glm::length(glm::vec3(tq[1]) - glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
  EXPECT_EQ(tq[1].w, 1.0f);  // v runs down: image-up is +y = cross(z, x)
  q.texcoords0.clear();
  EXPECT_TRUE(generateUvTangents(q).empty());
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// The guards are relative: a sphere of radius 1e-14 keeps the tangents of the unit sphere.
TEST(NumericsTangents, TinyMeshKeepsItsTangents) {
  Primitive unit = uvSphere(16, 8), tiny = unit;
  for (glm::vec3& p : tiny.positions) p *= 1e-14f;
  const std::vector<glm::vec4> a = generateUvTangents(unit), b = generateUvTangents(tiny);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(glm::length(a[i] - b[i]), 0.0f, 1e-4f) << i;
}

}  // namespace
}  // namespace gp
