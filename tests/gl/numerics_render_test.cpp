// Numerics issue, items 1-6 through the production renderer: tangent frames and the seam,
// M_tex and the background, depth range, large offsets, textures, and the NaN audit. Every
// measurement reads the audit output (RenderSettings::audit) from an RGBA32F target:
// reflection directions or the linear colour before the clamp and encode. Figures are
// printed as "[numerics] ..." lines and recorded in docs/numerics.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "gl/gl.h"
#include "gl_support.h"
#include "loader.h"
#include "plan/environment_prep.h"
#include "render/offscreen.h"
#include "test_scenes.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;

double angleDeg(glm::dvec3 a, glm::dvec3 b) {
  return glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

using test::Audit;
using test::uvSphere;

// Renders into the audit target: reflection directions unless `out` says otherwise. The
// background is left out unless `settings` asks for it.
Audit renderAudit(const Scene& scene, const RenderSettings& settings, const CameraPose& pose, int w, int h,
                  AuditOutput out = AuditOutput::Reflection) {
  return test::renderAudit(scene, settings, pose, w, h, out);
}

// The Khronos sample, copied into the repo with its licence (CC BY 4.0).
constexpr const char* kNtm = "tests/data/NormalTangentMirrorTest/NormalTangentMirrorTest.glb";

RenderSettings mirrorSettings(TangentFrameRequest frame = TangentFrameRequest::Auto) {
  RenderSettings s = test::worksheetSettings();
  s.part = 4;
  s.background.mode = BackgroundMode::Transparent;  // alpha 0 marks uncovered pixels
  s.tangent_frame = frame;
  return s;
}

CameraPose lookAt(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov_deg, double znear,
                  double zfar) {
  CameraPose pose;
  pose.camera.yfov = glm::radians(fov_deg);
  pose.camera.znear = znear;
  pose.camera.zfar = zfar;
  pose.world = glm::inverse(glm::lookAt(eye, target, up));
  return pose;
}

// An 8 x 8 RGB image of one texel value (a constant normal map).
Image constantImage(glm::ivec3 texel) { return test::constantImage(texel, 8); }

// The texel of a tangent-space normal tilted by `deg` toward +x (t = n * 0.5 + 0.5).
glm::ivec3 tiltedTexel(double deg) {
  const double r = glm::radians(deg);
  const glm::dvec3 n(std::sin(r), 0.0, std::cos(r));
  return glm::ivec3(glm::round((n * 0.5 + 0.5) * 255.0));
}

// A scene of one primitive with a mirror material, optionally normal-mapped with `normal_map`.
Scene oneMesh(Primitive prim, const Image* normal_map, glm::dmat4 world = glm::dmat4(1.0)) {
  Scene s;
  s.file = "numerics test scene";
  Material m;
  m.name = "mirror";
  if (normal_map) {
    s.images.push_back(*normal_map);
    m.normal_texture.image = 0;
  }
  s.materials.push_back(m);
  prim.material = 0;
  Mesh mesh;
  mesh.primitives.push_back(std::move(prim));
  s.meshes.push_back(std::move(mesh));
  s.instances.push_back({0, 0, world});
  s.env_kind = EnvKind::BuiltIn;
  return s;
}

// Largest angle between the directions of horizontally or vertically adjacent pixels inside
// the disc of radius `fraction` * `radius_px` around the image centre (the silhouette, where
// the un-bumped reflection itself turns fastest, is left out).
double maxAdjacentJump(const Audit& a, double radius_px, double fraction) {
  double worst = 0.0;
  const double cx = 0.5 * a.width, cy = 0.5 * a.height, lim = fraction * radius_px;
  auto inside = [&](int x, int y) {
    return a.covered(x, y) && std::hypot(x + 0.5 - cx, y + 0.5 - cy) < lim;
  };
  for (int y = 0; y + 1 < a.height; ++y)
    for (int x = 0; x + 1 < a.width; ++x) {
      if (!inside(x, y)) continue;
      if (inside(x + 1, y)) worst = std::max(worst, angleDeg(a.dir(x, y), a.dir(x + 1, y)));
      if (inside(x, y + 1)) worst = std::max(worst, angleDeg(a.dir(x, y), a.dir(x, y + 1)));
    }
  return worst;
}

// ---- Item 2: tangent frames -------------------------------------------------------------

// Camera on the +X axis: the z = 0 great circle (where the worksheet frame's sign flips) runs
// down the middle of the visible disc.
TEST(NumericsTangentFrame, SeamJumpOfTheWorksheetFrame) {
  const int size = 256;
  const CameraPose pose = lookAt({4, 0, 0}, {0, 0, 0}, {0, 1, 0}, 30.0, 0.1, 100.0);
  const double radius_px = std::tan(std::asin(0.25)) / std::tan(glm::radians(15.0)) * size / 2;
  const Image map = constantImage(tiltedTexel(30.0));
  const Audit plain = renderAudit(oneMesh(uvSphere(128, 64), nullptr), mirrorSettings(), pose, size, size);
  const double base = maxAdjacentJump(plain, radius_px, 0.9);
  double jump[3];
  const TangentFrameRequest frames[3] = {TangentFrameRequest::Uv, TangentFrameRequest::Gltf,
                                         TangentFrameRequest::Worksheet};
  const char* names[3] = {"uv", "gltf", "worksheet"};
  for (int f = 0; f < 3; ++f) {
    const Audit a = renderAudit(oneMesh(uvSphere(128, 64), &map), mirrorSettings(frames[f]), pose, size, size);
    jump[f] = maxAdjacentJump(a, radius_px, 0.9);
    std::printf(
        "[numerics] 30-degree normal map, max adjacent-pixel reflection jump, %s frame: %.2f deg "
        "(un-bumped %.2f deg, bound %.2f)\n",
        names[f], jump[f], base, 1.5 * base);
  }
  EXPECT_LE(jump[0], 1.5 * base) << "uv frame";
  EXPECT_LE(jump[1], 1.5 * base) << "gltf frame";
  EXPECT_GT(jump[2], 1.5 * base) << "the worksheet frame's seam at z = 0 should show";
}

// The gltf frame reads TANGENT: a TANGENT of (-dP/du, w = -1) is a valid frame whose x axis
// is mirrored, so the gltf render must differ from the uv one, and the uv render must not
// depend on TANGENT at all.
TEST(NumericsTangentFrame, GltfFrameReadsTangent) {
  const CameraPose pose = lookAt({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 30.0, 0.1, 100.0);
  const Image map = constantImage(tiltedTexel(30.0));
  Primitive flipped = uvSphere(64, 32);
  for (glm::vec4& t : flipped.tangents) t = glm::vec4(-glm::vec3(t), -1.0f);
  const Audit gltf = renderAudit(oneMesh(uvSphere(64, 32), &map), mirrorSettings(TangentFrameRequest::Gltf), pose, 64, 64);
  const Audit gltf_flipped = renderAudit(oneMesh(flipped, &map), mirrorSettings(TangentFrameRequest::Gltf), pose, 64, 64);
  const Audit uv_flipped = renderAudit(oneMesh(flipped, &map), mirrorSettings(TangentFrameRequest::Uv), pose, 64, 64);
  double d_gltf = 0.0, d_uv = 0.0;
  for (int y = 16; y < 48; ++y)
    for (int x = 16; x < 48; ++x) {
      d_gltf = std::max(d_gltf, angleDeg(gltf.dir(x, y), gltf_flipped.dir(x, y)));
      d_uv = std::max(d_uv, angleDeg(gltf.dir(x, y), uv_flipped.dir(x, y)));
    }
  std::printf("[numerics] mirrored TANGENT: gltf frame moves reflections by %.1f deg, uv frame by %.3f deg\n",
              d_gltf, d_uv);
  EXPECT_GT(d_gltf, 30.0);  // the 30-degree tilt mirrored: about 2 x 2 x 30 degrees apart
  EXPECT_LT(d_uv, 1.0);

  // The worksheet sample asks for its frame in the material.
  Scene ws = test::loadSource("samples/worksheet/worksheet.gltf");
  const Primitive& wp = ws.meshes[0].primitives[0];
  EXPECT_EQ(tangentFrameFor(wp, &ws.materials[size_t(wp.material)], TangentFrameRequest::Auto), TangentFrame::Worksheet);
  EXPECT_EQ(wp.uv_tangents.size(), wp.positions.size()) << "the loader fills the uv frame's tangents";
  // Through the loader: a file with TANGENT picks the gltf frame under auto and reads it.
  Scene ntm = test::loadSource(kNtm);
  ASSERT_FALSE(ntm.meshes.empty());
  const Primitive& prim = ntm.meshes[0].primitives[0];
  const Material* mat = &ntm.materials[size_t(prim.material)];
  EXPECT_TRUE(prim.hasTangents());
  EXPECT_EQ(prim.uv_tangents.size(), prim.positions.size()) << "the loader fills the uv frame's tangents";
  EXPECT_EQ(tangentFrameFor(prim, mat, TangentFrameRequest::Auto), TangentFrame::Gltf);
  EXPECT_EQ(tangentFrameFor(prim, mat, TangentFrameRequest::Gltf), TangentFrame::Gltf);
  EXPECT_EQ(tangentFrameFor(prim, mat, TangentFrameRequest::Uv), TangentFrame::Uv);
  EXPECT_TRUE(shaderKeyFor(prim, mat, EnvKind::BuiltIn, 4, TangentFrameRequest::Auto).tangent_attribute);
  Primitive stripped = prim;
  stripped.tangents.clear();
  EXPECT_EQ(tangentFrameFor(stripped, mat, TangentFrameRequest::Auto), TangentFrame::Uv);
  EXPECT_EQ(tangentFrameFor(stripped, mat, TangentFrameRequest::Gltf), TangentFrame::Uv);
}

// The bumped normal of an orthographic view along -Z: n is proportional to r - v.
glm::dvec3 bumpedNormal(const Audit& a, int x, int y) {
  return glm::normalize(a.dir(x, y) + glm::dvec3(0.0, 0.0, 1.0));
}

// NormalTangentMirrorTest (Khronos sample, CC BY 4.0, Analytical Graphics, Inc., Ed Mackey;
// tests/data/NormalTangentMirrorTest/LICENSE.md): tiles of hemispherical bumps, one
// column of real geometry and three normal-mapped columns with plain, v-mirrored and
// u-mirrored UVs. Correct: every bump is raised, i.e. its normals lean away from the bump's
// centre, on every tile. Checked per bump: the mean of dot(in-plane normal, outward unit
// vector) over the bump's pixels is positive for every bump.
TEST(NumericsTangentFrame, NormalTangentMirrorTest) {
  Scene scene = test::loadSource(kNtm);
  ASSERT_FALSE(scene.meshes.empty());
  CameraPose pose;
  pose.camera.type = Camera::Type::Orthographic;
  pose.camera.ymag = 1.25;
  pose.camera.znear = 0.01;
  pose.camera.zfar = 10.0;
  pose.world = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, -0.08, 3.0));
  const int w = 1024, h = 512;
  pose.camera.xmag = 2.5;
  RenderSettings s = mirrorSettings(TangentFrameRequest::Gltf);
  const Audit gltf = renderAudit(scene, s, pose, w, h);
  Scene stripped = scene;
  for (Mesh& m : stripped.meshes)
    for (Primitive& p : m.primitives) p.tangents.clear();
  s.tangent_frame = TangentFrameRequest::Uv;
  const Audit uv = renderAudit(stripped, s, pose, w, h);
  ASSERT_EQ(gltf.nonFinite(), 0);

  // Bumps: connected regions where the bumped normal leans more than 8 degrees.
  std::vector<int> label(size_t(w) * size_t(h), -1);
  struct Blob {
    double sx = 0, sy = 0;
    int n = 0;
    std::vector<int> pixels;
  };
  std::vector<Blob> blobs;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      auto leaning = [&](int px, int py) {
        return gltf.covered(px, py) && bumpedNormal(gltf, px, py).z < std::cos(glm::radians(8.0));
      };
      if (label[i] >= 0 || !leaning(x, y)) continue;
      Blob b;
      std::vector<int> stack = {int(i)};
      label[i] = int(blobs.size());
      while (!stack.empty()) {
        const int k = stack.back();
        stack.pop_back();
        const int kx = k % w, ky = k / w;
        b.sx += kx;
        b.sy += ky;
        ++b.n;
        b.pixels.push_back(k);
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : nb) {
          const int nx = kx + d[0], ny = ky + d[1];
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const size_t j = size_t(ny) * size_t(w) + size_t(nx);
          if (label[j] < 0 && leaning(nx, ny)) {
            label[j] = int(blobs.size());
            stack.push_back(int(j));
          }
        }
      }
      blobs.push_back(std::move(b));
    }
  int bumps = 0, inward = 0;
  double worst = 1.0;
  for (const Blob& b : blobs) {
    if (b.n < 400) continue;  // labels, corner marks and tile edges are small or thin
    const double cx = b.sx / b.n, cy = b.sy / b.n;
    double sum = 0.0;
    for (int k : b.pixels) {
      const int x = k % w, y = k / w;
      const glm::dvec3 n = bumpedNormal(gltf, x, y);
      // Screen y runs down, world y up.
      const glm::dvec2 out = glm::normalize(glm::dvec2(x - cx, cy - y) + glm::dvec2(1e-9));
      sum += glm::dot(glm::dvec2(n.x, n.y), out) / std::max(1e-9, glm::length(glm::dvec2(n.x, n.y)));
    }
    const double outwardness = sum / b.n;
    ++bumps;
    worst = std::min(worst, outwardness);
    if (outwardness <= 0.0) ++inward;
  }
  std::printf("[numerics] NormalTangentMirrorTest, gltf frame: %d bumps, least outward mean cosine %.3f\n", bumps,
              worst);
  EXPECT_GE(bumps, 30);
  EXPECT_EQ(inward, 0);
  EXPECT_GT(worst, 0.5);

  // uv frame (TANGENT stripped) against gltf: the generated tangents are not MikkTSpace's.
  std::vector<double> diffs;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (gltf.covered(x, y) && uv.covered(x, y)) diffs.push_back(angleDeg(bumpedNormal(gltf, x, y), bumpedNormal(uv, x, y)));
  ASSERT_FALSE(diffs.empty());
  std::sort(diffs.begin(), diffs.end());
  const double p99 = diffs[size_t(0.99 * double(diffs.size() - 1))], p999 = diffs[size_t(0.999 * double(diffs.size() - 1))];
  double mean = 0.0;
  for (double d : diffs) mean += d;
  mean /= double(diffs.size());
  std::printf(
      "[numerics] NormalTangentMirrorTest, uv (TANGENT stripped) vs gltf bumped normals: mean %.3f, "
      "99th percentile %.3f, 99.9th %.3f, max %.2f deg\n",
      mean, p99, p999, diffs.back());
  EXPECT_LE(p99, 2.0);
  EXPECT_LE(mean, 0.5);
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// A quad in the plane z = 0 facing +Z, x and y in [-1, 1], u = (x + 1) / 2, v = (1 - y) / 2,
// tangent +x, and the given vertex normals (left, right).
Primitive quad(glm::vec3 left_normal, glm::vec3 right_normal) {
  Primitive p;
  p.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  p.normals = {left_normal, right_normal, right_normal, left_normal};
  p.texcoords0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  p.tangents = {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}};
  p.indices = {0, 1, 2, 0, 2, 3};
  p.path = "test quad";
  return p;
}

CameraPose orthoFront() { return test::orthoFront(1.0); }

// The worksheet's rotate_to_normal in double (n unit).
glm::dvec3 rotateToNormal(glm::dvec3 n, glm::dvec3 v) {
  const double s = n.z >= 0.0 ? 1.0 : -1.0, a = -1.0 / (1.0 + std::abs(n.z)), b = n.x * n.y * a;
  return glm::dvec3(1.0 + n.x * n.x * a, b, -s * n.x) * v.x + glm::dvec3(s * b, s * (1.0 + n.y * n.y * a), -n.y) * v.y +
         n * v.z;
}

// ---- Item 1: the normal reaching the frame ------------------------------------------------

// The vertex normals lean +-60 degrees, so the interpolated normal at the quad's centre is
// (0, 0, 0.5): half length. The shader must normalise before the frame (rotate_to_normal or the
// vertex tangent): the expected reflection is computed from the normalised interpolant.
TEST(NumericsNormals, InterpolatedNormalIsNormalisedFirst) {
  const double s60 = std::sin(glm::radians(60.0)), c60 = 0.5;
  const Image map = constantImage(tiltedTexel(30.0));
  const glm::dvec3 t = glm::normalize(glm::dvec3(tiltedTexel(30.0)) / 255.0 * 2.0 - 1.0);
  const int size = 65;
  for (TangentFrameRequest frame : {TangentFrameRequest::Worksheet, TangentFrameRequest::Uv}) {
    const Scene scene = oneMesh(quad(glm::vec3(-s60, 0, c60), glm::vec3(s60, 0, c60)), &map);
    const Audit a = renderAudit(scene, mirrorSettings(frame), orthoFront(), size, size);
    double worst = 0.0, worst_unnormalised = 0.0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        if (!a.covered(x, y)) continue;
        const double qx = (x + 0.5) / size * 2.0 - 1.0;
        const glm::dvec3 interp(s60 * qx, 0.0, c60);
        auto bumped = [&](glm::dvec3 n) {
          if (frame == TangentFrameRequest::Worksheet) return glm::normalize(rotateToNormal(n, t));
          const glm::dvec3 tg = glm::normalize(glm::dvec3(1, 0, 0) - n * n.x / glm::dot(n, n));
          return glm::normalize(tg * t.x + glm::cross(glm::normalize(n), tg) * t.y + n * t.z);
        };
        const glm::dvec3 v(0, 0, -1);
        const glm::dvec3 want = glm::reflect(v, bumped(glm::normalize(interp)));
        const glm::dvec3 wrong = glm::reflect(v, bumped(interp));
        worst = std::max(worst, angleDeg(a.dir(x, y), want));
        worst_unnormalised = std::max(worst_unnormalised, angleDeg(wrong, want));
      }
    std::printf(
        "[numerics] interpolated normal of length 0.5..1, %s frame: reflection error %.3f deg "
        "(unnormalised it would be %.1f deg)\n",
        frame == TangentFrameRequest::Worksheet ? "worksheet" : "uv", worst, worst_unnormalised);
    EXPECT_LE(worst, 0.5);
    EXPECT_GT(worst_unnormalised, 5.0);
  }
}

// A zero normal and NaN normals (bad vertex data the loader would warn about or refuse, but a
// Scene can carry) never give NaN or Inf pixels: the guard replaces them before shading.
TEST(NumericsNormals, ZeroAndNanNormalsGiveNoNan) {
  const float nan = std::nanf("");
  const Image map = constantImage(tiltedTexel(30.0));
  const glm::vec3 bad[][2] = {{{0, 0, 0}, {0, 0, 0}}, {{nan, nan, nan}, {nan, nan, nan}}, {{0, 0, 0}, {0, 0, 1}}, {{1e-30f, 0, 0}, {0, 0, 1e-30f}}};
  for (const auto& normals : bad)
    for (const Image* m : {static_cast<const Image*>(nullptr), &map})
      for (TangentFrameRequest frame : {TangentFrameRequest::Worksheet, TangentFrameRequest::Uv, TangentFrameRequest::Gltf})
        for (AuditOutput out : {AuditOutput::LinearColor, AuditOutput::Reflection}) {
          Primitive q = quad(normals[0], normals[1]);
          if (normals[0].x != normals[0].x) q.tangents.assign(4, glm::vec4(nan));
          const Audit a = renderAudit(oneMesh(q, m), mirrorSettings(frame), orthoFront(), 16, 16, out);
          EXPECT_EQ(a.nonFinite(), 0) << "normals " << normals[0].x << "," << normals[1].z << (m ? " bumped" : "")
                                      << " frame " << int(frame);
        }
}

// ---- Item 3: the background ------------------------------------------------------------

TEST(NumericsBackground, SameBackgroundForAnEyeAt1e7) {
  for (const char* file : {"tests/data/orientation/orientation.gltf", "samples/worksheet/worksheet.gltf"}) {
    Scene scene = test::loadSource(file);
    scene.instances.clear();
    RenderSettings s = test::worksheetSettings();
    s.part = 2;
    CameraPose near_origin = lookAt({0, 0, 0}, {0.3, -0.2, -1}, {0, 1, 0}, 70.0, 0.1, 100.0);
    CameraPose far_away = near_origin;
    far_away.world[3] = glm::dvec4(1e7, 1e7, -1e7, 1.0);
    std::string err;
    const test::Pixels a = test::render(scene, s, near_origin, 96, 64, &err);
    const test::Pixels b = test::render(scene, s, far_away, 96, 64, &err);
    ASSERT_TRUE(err.empty()) << err;
    EXPECT_EQ(a.rgba, b.rgba) << file;
    const Audit da = renderAudit(scene, s, near_origin, 96, 64), db = renderAudit(scene, s, far_away, 96, 64);
    EXPECT_EQ(da.px, db.px) << file;
  }
}

// Two mirror spheres of distinct base colours, for depth tests: `a` in front of `b`.
Scene twoSpheres(glm::dvec3 ca, double ra, glm::dvec3 cb, double rb) {
  Scene s;
  s.file = "numerics two spheres";
  Material red, green;
  red.base_color_factor = glm::vec4(1, 0, 0, 1);
  green.base_color_factor = glm::vec4(0, 1, 0, 1);
  s.materials = {red, green};
  for (int k = 0; k < 2; ++k) {
    Mesh m;
    Primitive p = uvSphere(64, 32);
    p.material = k;
    m.primitives.push_back(p);
    s.meshes.push_back(m);
    const glm::dvec3 c = k == 0 ? ca : cb;
    const double r = k == 0 ? ra : rb;
    s.instances.push_back({k, k, glm::scale(glm::translate(glm::dmat4(1.0), c), glm::dvec3(r))});
  }
  s.env_kind = EnvKind::BuiltIn;
  return s;
}

// The background quad is drawn first with no depth test: an object at 0.9 x far stays visible.
// (Under reversed-Z the quad's clip z of 0.999 lies next to the near plane: with the depth
// test on it would hide everything.)
TEST(NumericsBackground, QuadNeverHidesGeometry) {
  Scene scene = twoSpheres({0, 0, -90}, 5, {0, 100, 0}, 1);
  RenderSettings s = test::worksheetSettings();
  s.part = 3;
  const CameraPose pose = lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 30.0, 0.1, 100.0);
  const Audit a = renderAudit(scene, s, pose, 32, 32, AuditOutput::LinearColor);
  const glm::vec4 c = a.at(16, 16);
  EXPECT_GT(c.x, 0.05f);
  EXPECT_EQ(c.y, 0.0f);
  EXPECT_EQ(c.z, 0.0f) << "the red sphere at 90 (far 100) must show, not the background";
}

// Reversed-Z with a 32F depth buffer: near 1e-6, far 1e9. An object at 100 renders, a nearer
// one hides a farther one 0.5 units behind it, and an object next to the far plane renders.
TEST(NumericsDepth, NearOneMillionthFarOneBillion) {
  RenderSettings s = test::worksheetSettings();
  s.part = 3;
  s.background.mode = BackgroundMode::Transparent;
  const CameraPose pose = lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 2.0, 1e-6, 1e9);
  {
    // Red in front (centre 100 away), green 0.5 behind it and offset: red must win the overlap.
    Scene scene = twoSpheres({0.3, 0, -100}, 1, {-0.3, 0, -100.5}, 1);
    const Audit a = renderAudit(scene, s, pose, 64, 64, AuditOutput::LinearColor);
    int red = 0, green_over_red = 0;
    for (int x = 26; x < 38; ++x) {
      const glm::vec4 c = a.at(x, 32);
      if (c.x > 0.0f && c.y == 0.0f) ++red;
      if (c.y > 0.0f) ++green_over_red;
    }
    std::printf("[numerics] near 1e-6 far 1e9: overlap of two spheres at 100 and 100.5: %d of 12 pixels red, %d green\n",
                red, green_over_red);
    EXPECT_EQ(red, 12);
    EXPECT_EQ(green_over_red, 0);
    // Why reversed-Z: in OpenGL's [-1, 1] depth the two front surfaces (99 and 99.5) round to
    // the same float depth, in reversed-Z they stay apart.
    auto depth = [](const glm::dmat4& proj, double d) {
      const glm::vec4 c = glm::mat4(proj) * glm::vec4(0.0f, 0.0f, -float(d), 1.0f);
      return c.z / c.w;
    };
    const glm::dmat4 gl_proj = cameraMatrices(pose, 64, 64, false).proj, rz_proj = cameraMatrices(pose, 64, 64, true).proj;
    EXPECT_EQ(depth(gl_proj, 99.0), depth(gl_proj, 99.5));
    EXPECT_NE(depth(rz_proj, 99.0), depth(rz_proj, 99.5));
  }
  {
    Scene scene = twoSpheres({0, 0, -0.97e9}, 2e6, {0, 1e9, 0}, 1);
    const Audit a = renderAudit(scene, s, pose, 32, 32, AuditOutput::LinearColor);
    EXPECT_TRUE(a.covered(16, 16)) << "an object just inside the far plane";
    EXPECT_GT(a.at(16, 16).x, 0.0f);
  }
}

// ---- Item 4: large world offsets ---------------------------------------------------------

// The exact reflection off the analytic sphere (centre c, radius r) for the ray through
// pixel (x, y) of `pose`, in double; false where the ray misses.
bool analyticReflection(const CameraPose& pose, int w, int h, int x, int y, glm::dvec3 c, double r, glm::dvec3* out) {
  const double t = std::tan(0.5 * pose.camera.yfov), aspect = double(w) / h;
  const double sx = ((x + 0.5) / w * 2.0 - 1.0) * t * aspect, sy = (1.0 - (y + 0.5) / h * 2.0) * t;
  const glm::dvec3 eye(pose.world[3]);
  const glm::dvec3 d = glm::normalize(glm::dmat3(pose.world) * glm::dvec3(sx, sy, -1.0));
  const glm::dvec3 oc = eye - c;
  const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - r * r);
  if (disc < 0.0) return false;
  const glm::dvec3 p = eye + d * (-b - std::sqrt(disc));
  *out = glm::reflect(d, glm::normalize(p - c));
  return true;
}

TEST(NumericsLargeOffset, MirrorBallAt1e5) {
  const int size = 128;
  const glm::dvec3 far_centre(1e5, 0, 0);
  auto pose_at = [](glm::dvec3 c) { return lookAt(c + glm::dvec3(0.6, 0.8, 3.5), c, {0, 1, 0}, 30.0, 0.1, 100.0); };
  RenderSettings s = mirrorSettings();
  s.part = 3;
  const Audit at_origin = renderAudit(oneMesh(uvSphere(256, 128), nullptr), s, pose_at({0, 0, 0}), size, size);
  const Audit far = renderAudit(oneMesh(uvSphere(256, 128), nullptr, glm::translate(glm::dmat4(1.0), far_centre)), s,
                                pose_at(far_centre), size, size);
  double vs_origin = 0.0, vs_exact = 0.0;
  int n = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      if (!far.covered(x, y) || !at_origin.covered(x, y)) continue;
      vs_origin = std::max(vs_origin, angleDeg(far.dir(x, y), at_origin.dir(x, y)));
      glm::dvec3 want;
      // Inner 90 % of the disc: at the silhouette the tessellated sphere parts from the exact one.
      glm::dvec3 probe;
      if (!analyticReflection(pose_at(far_centre), size, size, x, y, far_centre, 0.9, &probe)) continue;
      if (analyticReflection(pose_at(far_centre), size, size, x, y, far_centre, 1.0, &want)) {
        vs_exact = std::max(vs_exact, angleDeg(far.dir(x, y), want));
        ++n;
      }
    }
  // What it would be without camera-relative rendering: float world positions at 1e5 (an ulp
  // of 2^-7) and a float eye, for the points of the visible cap.
  double float_world = 0.0;
  {
    const CameraPose pose = pose_at(far_centre);
    const glm::vec3 eye_f(glm::dvec3(pose.world[3]));
    for (int y = 0; y < size; y += 2)
      for (int x = 0; x < size; x += 2) {
        glm::dvec3 want;
        if (!analyticReflection(pose, size, size, x, y, far_centre, 0.9, &want)) continue;
        analyticReflection(pose, size, size, x, y, far_centre, 1.0, &want);
        // Recover the hit point, round it to float as a world-space vertex shader would.
        const double t = std::tan(0.5 * pose.camera.yfov);
        const glm::dvec3 eye(pose.world[3]);
        const glm::dvec3 d = glm::normalize(glm::dmat3(pose.world) *
                                            glm::dvec3(((x + 0.5) / size * 2 - 1) * t, (1 - (y + 0.5) / size * 2) * t, -1));
        const glm::dvec3 oc = eye - far_centre;
        const double b = glm::dot(oc, d);
        const glm::dvec3 p = eye + d * (-b - std::sqrt(b * b - (glm::dot(oc, oc) - 1.0)));
        const glm::vec3 v_f = glm::vec3(p) - eye_f;
        const glm::dvec3 r = glm::reflect(glm::normalize(glm::dvec3(v_f)), glm::normalize(p - far_centre));
        float_world = std::max(float_world, angleDeg(r, want));
      }
  }
  std::printf(
      "[numerics] mirror ball at 1e5: reflection vs the same ball at the origin %.4f deg, vs the exact sphere "
      "%.3f deg (%d px); float world coordinates would give %.3f deg\n",
      vs_origin, vs_exact, n, float_world);
  EXPECT_LT(vs_origin, 0.1);
  EXPECT_LT(vs_exact, 0.5);
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// ---- Item 5: textures ----------------------------------------------------------------------

TEST(NumericsTextures, NormalMapIsLinearAndEnvironmentTrilinear) {
  ASSERT_TRUE(test::ensureContext());
  Scene scene = test::loadSource("samples/worksheet/worksheet.gltf");
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err) && r.setScene(scene, test::worksheetSettings(), &err)) << err;
  const int image = scene.materials[0].normal_texture.image;
  ASSERT_NE(r.textureId(image), 0u);
  glBindTexture(GL_TEXTURE_2D, r.textureId(image));
  GLint internal = 0;
  glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_INTERNAL_FORMAT, &internal);
  // An RGB map is uploaded as four channels (loader/image/mipmaps.h uploadLevels), linear.
  EXPECT_EQ(internal, GL_RGBA8) << "a normal map is linear data, never sRGB-decoded";
  glBindTexture(GL_TEXTURE_2D, 0);

  EXPECT_TRUE(glIsEnabled(GL_TEXTURE_CUBE_MAP_SEAMLESS));
  ASSERT_NE(r.environmentTexture(), 0u);
  glBindTexture(GL_TEXTURE_CUBE_MAP, r.environmentTexture());
  GLint min_filter = 0, w0 = 0, w1 = 0, wlast = 0;
  glGetTexParameteriv(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, &min_filter);
  glGetTexLevelParameteriv(GL_TEXTURE_CUBE_MAP_POSITIVE_X, 0, GL_TEXTURE_WIDTH, &w0);
  glGetTexLevelParameteriv(GL_TEXTURE_CUBE_MAP_POSITIVE_X, 1, GL_TEXTURE_WIDTH, &w1);
  glGetTexLevelParameteriv(GL_TEXTURE_CUBE_MAP_POSITIVE_X, int(std::log2(double(w0))), GL_TEXTURE_WIDTH, &wlast);
  glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
  EXPECT_EQ(min_filter, GL_LINEAR_MIPMAP_LINEAR);
  EXPECT_EQ(w1, w0 / 2);
  EXPECT_EQ(wlast, 1) << "the full mip chain";
}

// Texel (128, 128, 255) is 0.5/255 off flat in x and y: a 0.32-degree tilt, 0.64 degrees
// after reflection.
TEST(NumericsTextures, FlatTexelWithinHalfTexelOfUnbumped) {
  const CameraPose pose = lookAt({0.5, 0.4, 4}, {0, 0, 0}, {0, 1, 0}, 30.0, 0.1, 100.0);
  const Audit plain = renderAudit(oneMesh(uvSphere(64, 32), nullptr), mirrorSettings(), pose, 96, 96);
  const Image flat = constantImage({128, 128, 255});
  for (TangentFrameRequest f : {TangentFrameRequest::Worksheet, TangentFrameRequest::Uv, TangentFrameRequest::Gltf}) {
    const Audit a = renderAudit(oneMesh(uvSphere(64, 32), &flat), mirrorSettings(f), pose, 96, 96);
    double worst = 0.0;
    for (int y = 0; y < 96; ++y)
      for (int x = 0; x < 96; ++x)
        if (a.covered(x, y) && plain.covered(x, y)) worst = std::max(worst, angleDeg(a.dir(x, y), plain.dir(x, y)));
    std::printf("[numerics] texel (128,128,255) vs un-bumped, frame %d: max %.3f deg\n", int(f), worst);
    EXPECT_LE(worst, 0.64);
  }
}

// A float normal map of exact 0.5 texels: t = 2 * 0.5 - 1 = 0, a zero vector.
Image halfFloatImage() {
  Image img;
  img.width = img.height = 4;
  img.channels = 3;
  img.pixelsf.assign(4 * 4 * 3, 0.5f);
  return img;
}

TEST(NumericsTextures, HalfTexelsGiveNoNan) {
  const CameraPose pose = lookAt({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 30.0, 0.1, 100.0);
  const Image grey = constantImage({128, 128, 128}), half = halfFloatImage();
  for (const Image* m : {&grey, &half})
    for (TangentFrameRequest f : {TangentFrameRequest::Worksheet, TangentFrameRequest::Uv, TangentFrameRequest::Gltf})
      for (AuditOutput out : {AuditOutput::LinearColor, AuditOutput::Reflection}) {
        const Audit a = renderAudit(oneMesh(uvSphere(32, 16), m), mirrorSettings(f), pose, 32, 32, out);
        EXPECT_EQ(a.nonFinite(), 0) << (m == &half ? "exact 0.5" : "(128,128,128)") << " frame " << int(f);
      }
}

// Looking at the edge between the +X and +Z cube faces (world direction (-1, 0, 1) under the
// lookup rule) with a field of view where a texel spans many pixels: seamless filtering blends
// across the edge; without it each face clamps to its own edge and the colour steps.
TEST(NumericsTextures, SeamlessCubeMapAtAFaceEdge) {
  Scene scene = test::loadSource("tests/data/orientation/orientation.gltf");
  scene.instances.clear();
  RenderSettings s = test::worksheetSettings();
  s.part = 2;
  const CameraPose pose = lookAt({0, 0, 0}, glm::normalize(glm::dvec3(-1, 0.3, 1)), {0, 1, 0}, 4.0, 0.1, 10.0);
  const Audit a = renderAudit(scene, s, pose, 64, 64, AuditOutput::LinearColor);
  int blended = 0;
  for (int x = 0; x < 64; ++x) {
    const glm::vec4 c = a.at(x, 32);  // px is red, pz blue
    if (std::min(c.x, c.z) > 0.05f * std::max(c.x, c.z)) ++blended;
  }
  std::printf("[numerics] cube face edge +X/+Z: %d of 64 pixels blend both faces\n", blended);
  EXPECT_GE(blended, 4);
}

// Builds the sphere with its seam (duplicated u = 0 / 1 vertices) at -Z (phi0 = -pi) or at +Z
// (phi0 = 0, u running 0.5..1.5 over the same surface: REPEAT makes the mapping identical).
// `wrap_seam`: the bad mesh, whose last column reuses the u = 0 vertices (one triangle spans
// u 63/64 .. 0, so its derivatives pick the smallest mip).
Primitive seamSphere(double phi0, bool wrap_seam = false) {
  Primitive p = uvSphere(64, 32);
  const int seg = 64, rings = 32;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j <= seg; ++j) {
      const size_t k = size_t(i * (seg + 1) + j);
      const double u = (i == 0 || i == rings) ? (j + 0.5) / seg : double(j) / seg;
      const double theta = kPi * i / rings, phi = phi0 + 2.0 * kPi * u;
      const glm::dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      p.positions[k] = p.normals[k] = glm::vec3(d);
      p.texcoords0[k].x = float(u + (phi0 + kPi) / (2.0 * kPi));
      p.tangents[k] = glm::vec4(float(std::cos(phi)), 0.0f, float(-std::sin(phi)), 1.0f);
    }
  if (wrap_seam)
    for (uint32_t& idx : p.indices)
      if (idx % uint32_t(seg + 1) == uint32_t(seg) && idx / uint32_t(seg + 1) != 0 && idx / uint32_t(seg + 1) != uint32_t(rings))
        idx -= uint32_t(seg);
  return p;
}

TEST(NumericsTextures, NormalMapSeamShowsNoWrongMipLine) {
  // A fine checker of +-30-degree tilts (2 x 2 texels): every coarser mip averages it flat.
  Image map;
  map.width = 256;
  map.height = 128;
  map.channels = 3;
  const glm::ivec3 plus = tiltedTexel(30.0), minus(255 - plus.x, plus.y, plus.z);
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const glm::ivec3 t = ((x / 2 + y / 2) % 2) ? plus : minus;
      for (int c = 0; c < 3; ++c) map.pixels8.push_back(uint8_t(t[c]));
    }
  const CameraPose pose = lookAt({0, 0, -3.2}, {0, 0, 0}, {0, 1, 0}, 40.0, 0.1, 100.0);
  const RenderSettings s = mirrorSettings(TangentFrameRequest::Gltf);
  const Audit seam_in_view = renderAudit(oneMesh(seamSphere(-kPi), &map), s, pose, 256, 256);
  const Audit seam_behind = renderAudit(oneMesh(seamSphere(0.0), &map), s, pose, 256, 256);
  const Audit wrapped = renderAudit(oneMesh(seamSphere(-kPi, true), &map), s, pose, 256, 256);
  double good = 0.0, bad = 0.0;
  for (int y = 32; y < 224; ++y)
    for (int x = 96; x < 160; ++x) {
      if (!seam_in_view.covered(x, y) || !seam_behind.covered(x, y)) continue;
      good = std::max(good, angleDeg(seam_in_view.dir(x, y), seam_behind.dir(x, y)));
      if (wrapped.covered(x, y)) bad = std::max(bad, angleDeg(wrapped.dir(x, y), seam_behind.dir(x, y)));
    }
  std::printf(
      "[numerics] normal-map seam seen head-on vs the same surface with the seam behind: max %.3f deg "
      "(a mesh whose seam triangle wraps u: %.1f deg)\n",
      good, bad);
  EXPECT_LE(good, 3.0);  // float rounding of the rebuilt vertices on a 2-texel checker
  EXPECT_GT(bad, 10.0) << "the comparison must see a wrong-mip line";
}

// ---- Item 6: the NaN audit ---------------------------------------------------------------

TEST(NumericsNanAudit, SamplesAndExtremesHaveNoNanOrInf) {
  struct Sample {
    const char* file;
    const char* env;
  } samples[] = {{"samples/worksheet/worksheet.gltf", ""},
                 {"samples/nissibeach/nissibeach.gltf", ""},
                 {"tests/data/orientation/orientation.gltf", ""},
                 {"samples/worksheet/worksheet.gltf", "none"},
                 {kNtm, ""}};
  int renders = 0;
  for (const Sample& smp : samples) {
    Scene scene = test::loadSource(smp.file, smp.env);
    std::vector<NamedPose> poses;
    std::string err;
    ASSERT_TRUE(selectCameras(scene, "", 1.0, &poses, &err)) << err;
    for (int part = 1; part <= 4; ++part)
      for (TangentFrameRequest f : {TangentFrameRequest::Auto, TangentFrameRequest::Worksheet, TangentFrameRequest::Uv,
                                    TangentFrameRequest::Gltf})
        for (AuditOutput out : {AuditOutput::LinearColor, AuditOutput::Reflection}) {
          if (part < 4 && f != TangentFrameRequest::Auto) continue;
          RenderSettings s = test::worksheetSettings();
          s.part = part;
          s.tangent_frame = f;
          const Audit a = renderAudit(scene, s, poses[0].pose, 64, 64, out);
          ++renders;
          EXPECT_EQ(a.nonFinite(), 0) << smp.file << " part " << part << " frame " << int(f) << " audit " << int(out);
        }
  }
  // Extreme cameras on the worksheet sample: near 1e-6 / far 1e9, infinite far, fov 179.9
  // and 0.01 degrees, aspect 1e-4 / 1e4 (as 1 x 200 and 200 x 1 pixel views, rounded).
  Scene ws = test::loadSource("samples/worksheet/worksheet.gltf");
  struct Cam {
    double fov, znear, zfar;
    int w, h;
  } cams[] = {
      {45, 1e-6, 1e9, 64, 64}, {45, 0.1, 0.0, 64, 64}, {179.9, 0.1, 100, 64, 64}, {0.01, 0.1, 100, 64, 64}, {45, 0.1, 100, 1, 200}, {45, 0.1, 100, 200, 1}};
  for (const Cam& c : cams)
    for (AuditOutput out : {AuditOutput::LinearColor, AuditOutput::Reflection}) {
      const CameraPose pose = lookAt({0.3, 0.2, 3}, {0, 0, 0}, {0, 1, 0}, c.fov, c.znear, c.zfar);
      const Audit a = renderAudit(ws, test::worksheetSettings(), pose, c.w, c.h, out);
      ++renders;
      EXPECT_EQ(a.nonFinite(), 0) << "fov " << c.fov << " near " << c.znear << " far " << c.zfar;
    }
  // The worksheet frame at n.z = -1e-12: a quad whose normals are (+-1, 0, -1e-12).
  const Image map = constantImage(tiltedTexel(30.0));
  for (AuditOutput out : {AuditOutput::LinearColor, AuditOutput::Reflection}) {
    const Scene q = oneMesh(quad({1, 0, -1e-12f}, {1, 0, -1e-12f}), &map,
                            glm::rotate(glm::dmat4(1.0), kPi / 2, glm::dvec3(0, 1, 0)) *
                                glm::rotate(glm::dmat4(1.0), -kPi / 2, glm::dvec3(0, 1, 0)));
    const Audit a = renderAudit(q, mirrorSettings(TangentFrameRequest::Worksheet), orthoFront(), 16, 16, out);
    ++renders;
    EXPECT_EQ(a.nonFinite(), 0);
  }
  std::printf("[numerics] NaN audit: %d audit renders, no NaN or Inf pixel\n", renders);
}

// The audit must see a NaN when one is there: an exact 0.5 float texel gives t = 0, and with
// the guards dropped (AUDIT_UNGUARDED) normalize(0) is NaN in every covered pixel.
TEST(NumericsNanAudit, PlantedNanIsCaught) {
  const CameraPose pose = lookAt({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 30.0, 0.1, 100.0);
  const Image half = halfFloatImage();
  RenderSettings s = mirrorSettings(TangentFrameRequest::Uv);
  s.audit_unguarded = true;
  const Audit planted = renderAudit(oneMesh(uvSphere(32, 16), &half), s, pose, 32, 32, AuditOutput::Reflection);
  s.audit_unguarded = false;
  const Audit guarded = renderAudit(oneMesh(uvSphere(32, 16), &half), s, pose, 32, 32, AuditOutput::Reflection);
  std::printf("[numerics] planted NaN (0.5 texel, guard dropped): %d non-finite values; guarded: %d\n",
              planted.nonFinite(), guarded.nonFinite());
  EXPECT_GT(planted.nonFinite(), 0);
  EXPECT_EQ(guarded.nonFinite(), 0);
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// Every other scene the project ships (samples/*, tests/data/assets, builtin, the zero-length
// normal file) in Parts 2 and 4 through both audits. Each file is named below, as one that
// must load and draw or one the loader refuses (the loader tests own those), so that a scene
// that stops loading fails here instead of being skipped.
TEST(NumericsNanAudit, EveryLoadableTestSceneHasNoNanOrInf) {
  namespace fs = std::filesystem;
  std::set<std::string> drawn = {
      "samples/hdr/hdr.gltf", "samples/nissibeach/nissibeach.gltf", "samples/rough/rough.gltf",
      "samples/worksheet/worksheet.gltf", "tests/data/assets/alpha.gltf", "tests/data/assets/double_sided.gltf",
      "tests/data/assets/mirrored.gltf", "tests/data/assets/no_scenes.gltf", "tests/data/assets/ortho_camera.gltf",
      "tests/data/assets/packed_maps.gltf",
      "tests/data/assets/points_lines.gltf", "tests/data/assets/quad_modes.gltf",
      "tests/data/assets/quantized.gltf", "tests/data/assets/samplers.gltf", "tests/data/assets/scaled_camera.gltf",
      "tests/data/assets/skin_morph.gltf", "tests/data/assets/sparse.gltf", "tests/data/assets/texcoord1.gltf",
      "tests/data/assets/texture_transform.gltf", "tests/data/assets/unlit.gltf", "tests/data/assets/used_unknown.gltf",
      "tests/data/builtin/sphere.gltf", "tests/data/hostile/normal_zero_length.gltf"};
  for (const std::string& f : test::pbrSampleFiles()) drawn.insert(f);
  // Refused: a required extension the tool does not support (exit 5).
  const std::set<std::string> refused = {"tests/data/assets/required_unknown.gltf"};
  std::vector<std::string> files;
  for (const char* dir : {"samples", "tests/data/assets", "tests/data/builtin"})
    for (const auto& e : fs::recursive_directory_iterator(std::string(GP_SOURCE_DIR) + "/" + dir))
      if (e.path().extension() == ".gltf" || e.path().extension() == ".glb")
        files.push_back(fs::relative(e.path(), GP_SOURCE_DIR).string());
  files.push_back("tests/data/hostile/normal_zero_length.gltf");
  std::sort(files.begin(), files.end());
  int renders = 0, scenes = 0;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    ASSERT_EQ(int(drawn.count(file)) + int(refused.count(file)), 1)
        << "a scene this test does not name: add it to one of its lists";
    Scene scene;
    LoadError e;
    LoadOptions lo;
    lo.shading = Shading::Pbr;  // decodes the pbr maps too, for the pbr passes below
    const bool loaded = loadScene(std::string(GP_SOURCE_DIR) + "/" + file, lo, &scene, &e);
    if (refused.count(file)) {
      EXPECT_FALSE(loaded);
      continue;
    }
    ASSERT_TRUE(loaded) << e.message;
    std::vector<NamedPose> poses;
    std::string err;
    ASSERT_FALSE(scene.instances.empty());
    ASSERT_TRUE(selectCameras(scene, "", 1.0, &poses, &err)) << err;
    ++scenes;
    // The worksheet path in Parts 2 and 4, and the pbr shading (docs/pbr.md) in Parts 3 and 4
    // with its environment prepared as the front ends do.
    Scene pbr_scene = scene;
    RenderSettings pbr = test::worksheetSettings();
    pbr.shading = Shading::Pbr;
    PrepareInfo prep;
    prepareEnvironment(&pbr_scene, pbr, PrepareOptions{}, &prep);
    for (int pass : {2, 4, -3, -4})
      for (AuditOutput out : {AuditOutput::LinearColor, AuditOutput::Reflection}) {
        const int part = pass < 0 ? -pass : pass;
        RenderSettings s = pass < 0 ? pbr : test::worksheetSettings();
        s.part = part;
        const Audit a = renderAudit(pass < 0 ? pbr_scene : scene, s, poses[0].pose, 48, 48, out);
        ++renders;
        EXPECT_EQ(a.nonFinite(), 0) << file << " part " << part << " audit " << int(out);
      }
  }
  std::printf("[numerics] NaN audit over %d further scenes: %d audit renders, no NaN or Inf pixel\n", scenes, renders);
  EXPECT_EQ(scenes, int(drawn.size()));
}

}  // namespace
}  // namespace gp
