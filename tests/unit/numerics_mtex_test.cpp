// Numerics issue, item 3 on the CPU: M_tex as uploaded (computed in double, cast to float,
// multiplied in float as the vertex shader does) against the analytic background direction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "plan/camera.h"

namespace gp {
namespace {

double angleDeg(glm::dvec3 a, glm::dvec3 b) {
  return glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

// preview.vert in float: t = M_tex * (p, 1), v_texdir = t.w < 0 ? -t.xyz : t.xyz (no divide).
glm::dvec3 shaderDirection(const glm::mat4& mtex, glm::vec4 clip) {
  glm::vec4 t(0.0f);
  for (int c = 0; c < 4; ++c) t += mtex[c] * clip[c];  // column by column, in float
  const glm::vec3 d = t.w < 0.0f ? -glm::vec3(t) : glm::vec3(t);
  return glm::dvec3(d);
}

// The world direction through the clip position (x, y), from the camera's own axes (the
// node's world matrix, scale and shear included) and the field of view.
glm::dvec3 analyticDirection(const CameraPose& pose, double aspect, double x, double y) {
  const double t = std::tan(0.5 * pose.camera.yfov);
  const glm::dvec3 cam(x * t * aspect, y * t, -1.0);
  return glm::dmat3(pose.world) * cam;
}

const glm::vec4 kClipPoints[] = {{-1, -1, 0.999f, 1}, {1, -1, 0.999f, 1}, {-1, 1, 0.999f, 1}, {1, 1, 0.999f, 1}, {0, 0, 0.999f, 1}, {1, 0, 0.999f, 1}, {0, -1, 0.999f, 1}, {0.3f, -0.7f, 0.999f, 1}};

TEST(NumericsMtex, IndependentOfTheEyePosition) {
  CameraPose a;
  a.world = glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1, 2, 3)));
  CameraPose b = a;
  b.world[3] = glm::dvec4(1e7, -1e7, 1e7, 1.0);
  for (bool reversed : {true, false}) {
    const glm::mat4 ma(cameraMatrices(a, 640, 480, reversed).mtex), mb(cameraMatrices(b, 640, 480, reversed).mtex);
    EXPECT_EQ(ma, mb) << "M_tex must not see the translation";
  }
}

// A camera node with scale (1, 2, 1): the view's rotational part is not orthonormal, and only
// inverse(mat3(V)) maps camera directions back to the world (conventions.md).
TEST(NumericsMtex, ScaledAndShearedViewUseTheInverse) {
  glm::dmat4 sheared(1.0);
  sheared[1][0] = 0.5;  // x += 0.5 y
  const glm::dmat4 worlds[] = {glm::scale(glm::dmat4(1.0), glm::dvec3(1, 2, 1)),
                               glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0, 1, 0)) * sheared};
  const char* names[] = {"scale (1,2,1)", "shear"};
  for (int k = 0; k < 2; ++k) {
    CameraPose pose;
    pose.world = worlds[k];
    pose.camera.yfov = glm::radians(90.0);
    pose.camera.znear = 0.1;
    pose.camera.zfar = 100.0;
    const CameraMatrices m = cameraMatrices(pose, 512, 512, true);
    // The transposed rotation (right only for orthonormal views), for the figure.
    const glm::dmat4 transposed = glm::dmat4(glm::transpose(glm::dmat3(m.view))) * glm::inverse(m.proj);
    double err = 0.0, err_t = 0.0;
    for (const glm::vec4& c : kClipPoints) {
      const glm::dvec3 want = analyticDirection(pose, 1.0, c.x, c.y);
      err = std::max(err, angleDeg(shaderDirection(glm::mat4(m.mtex), c), want));
      err_t = std::max(err_t, angleDeg(shaderDirection(glm::mat4(transposed), c), want));
    }
    std::printf("[numerics] M_tex with a %s camera node: inverse %.2g deg, transpose would be %.1f deg off\n",
                names[k], err, err_t);
    EXPECT_LE(err, 1e-4) << names[k];
    EXPECT_GT(err_t, 1.0) << names[k] << ": the case must tell the transpose apart";
  }
}

struct Extreme {
  const char* name;
  double fov_deg, aspect, znear, zfar;
};

TEST(NumericsMtex, FloatDirectionErrorAtExtremes) {
  const Extreme cases[] = {
      {"near 1e-6 far 1e9", 60.0, 1.0, 1e-6, 1e9},
      {"infinite far", 60.0, 1.0, 1e-3, 0.0},
      {"fov 0.01 deg", 0.01, 1.0, 0.1, 100.0},
      {"fov 179.9 deg", 179.9, 1.0, 0.1, 100.0},
      {"aspect 1e-4", 60.0, 1e-4, 0.1, 100.0},
      {"aspect 1e4", 60.0, 1e4, 0.1, 100.0},
      {"all at once", 179.9, 1e4, 1e-6, 0.0},
  };
  const glm::dmat4 rotated = glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(1e5, 2.0, -3e4)), 2.1,
                                         glm::normalize(glm::dvec3(-0.3, 1.0, 0.4)));
  double overall = 0.0;
  for (const Extreme& c : cases)
    for (bool reversed : {true, false}) {
      CameraPose pose;
      pose.world = rotated;
      pose.camera.yfov = glm::radians(c.fov_deg);
      pose.camera.znear = c.znear;
      pose.camera.zfar = c.zfar;
      // Viewport sizes with exactly this aspect.
      const int w = c.aspect >= 1.0 ? int(c.aspect) : 1, h = c.aspect >= 1.0 ? 1 : int(std::lround(1.0 / c.aspect));
      const CameraMatrices m = cameraMatrices(pose, w, h, reversed);
      const glm::mat4 uploaded(m.mtex);
      double err = 0.0;
      for (const glm::vec4& p : kClipPoints) {
        err = std::max(err, angleDeg(shaderDirection(uploaded, p), analyticDirection(pose, c.aspect, p.x, p.y)));
      }
      std::printf("[numerics] background direction, float M_tex, %s (%s): max error %.2g deg\n", c.name,
                  reversed ? "reversed-Z" : "GL depth", err);
      EXPECT_LE(err, 1e-4) << c.name << (reversed ? " reversed-Z" : " GL depth");
      overall = std::max(overall, err);
    }
  std::printf("[numerics] background direction, float M_tex, all extremes: max error %.2g deg\n", overall);
}

// Clip z = 0 with an infinite far plane under reversed-Z is a point at infinity: P^-1 gives
// w = 0 there. The shader's rule (sign of w, no divide) still yields the direction, where a
// divide by w gives Inf or NaN.
TEST(NumericsMtex, DirectionAtInfinityNeedsNoDivide) {
  CameraPose pose;
  pose.world = glm::rotate(glm::dmat4(1.0), 0.3, glm::dvec3(1, 0, 0));
  pose.camera.yfov = glm::radians(50.0);
  pose.camera.znear = 0.1;
  pose.camera.zfar = 0.0;
  const CameraMatrices m = cameraMatrices(pose, 300, 200, true);
  const glm::mat4 uploaded(m.mtex);
  const glm::vec4 at_infinity(0.5f, -0.25f, 0.0f, 1.0f);
  glm::vec4 t(0.0f);
  for (int c = 0; c < 4; ++c) t += uploaded[c] * at_infinity[c];
  EXPECT_EQ(t.w, 0.0f);
  const glm::vec3 divided = glm::vec3(t) / t.w;
  EXPECT_FALSE(std::isfinite(divided.x) && std::isfinite(divided.y) && std::isfinite(divided.z));
  EXPECT_LE(angleDeg(shaderDirection(uploaded, at_infinity), analyticDirection(pose, 1.5, 0.5, -0.25)), 1e-4);
}

}  // namespace
}  // namespace gp
