// M_tex and the auto camera: clip-space corners map to frustum corner directions.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "plan/camera.h"

namespace gp {
namespace {

// The world direction of the frustum corner (sx, sy) in {-1, 1}^2, built from the camera's
// own axes and field of view, independently of any matrix inverse.
glm::dvec3 frustumCorner(const CameraPose& pose, double aspect, double sx, double sy) {
  const double t = std::tan(0.5 * pose.camera.yfov);
  const glm::dvec3 right = glm::normalize(glm::dvec3(pose.world[0]));
  const glm::dvec3 up = glm::normalize(glm::dvec3(pose.world[1]));
  const glm::dvec3 back = glm::normalize(glm::dvec3(pose.world[2]));
  return glm::normalize(right * (sx * t * aspect) + up * (sy * t) - back);
}

glm::dvec3 mtexDirection(const CameraMatrices& m, double x, double y) {
  const glm::dvec4 t = m.mtex * glm::dvec4(x, y, 0.999, 1.0);
  return glm::normalize(t.w < 0.0 ? -glm::dvec3(t) : glm::dvec3(t));
}

struct Case {
  const char* name;
  glm::dmat4 world;
  int width, height;
  double yfov, znear, zfar;
};

TEST(Mtex, QuadCornersMapToFrustumCorners) {
  const glm::dmat4 rotated = glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(3.0, -2.0, 7.5)),
                                         glm::radians(37.0), glm::normalize(glm::dvec3(0.3, 1.0, -0.2)));
  const Case cases[] = {
      {"identity", glm::dmat4(1.0), 512, 512, glm::radians(45.0), 0.1, 100.0},
      {"translated+rotated", rotated, 512, 512, glm::radians(60.0), 0.5, 50.0},
      {"wide", rotated, 1280, 400, glm::radians(30.0), 0.01, 1000.0},
      {"tall+infinite", glm::rotate(glm::dmat4(1.0), glm::radians(170.0), glm::dvec3(1, 0, 0)), 300, 900,
       glm::radians(90.0), 0.1, 0.0},
  };
  for (const Case& c : cases) {
    CameraPose pose;
    pose.world = c.world;
    pose.camera.yfov = c.yfov;
    pose.camera.znear = c.znear;
    pose.camera.zfar = c.zfar;
    const double aspect = double(c.width) / c.height;
    for (bool reversed : {true, false}) {
      const CameraMatrices m = cameraMatrices(pose, c.width, c.height, reversed);
      for (double sx : {-1.0, 1.0})
        for (double sy : {-1.0, 1.0}) {
          const glm::dvec3 want = frustumCorner(pose, aspect, sx, sy);
          const glm::dvec3 got = mtexDirection(m, sx, sy);
          EXPECT_NEAR(glm::length(got - want), 0.0, 1e-9)
              << c.name << (reversed ? " reversed-Z" : " GL depth") << " corner " << sx << "," << sy;
        }
      // The centre of the quad looks along the camera's forward axis.
      EXPECT_NEAR(glm::length(mtexDirection(m, 0, 0) + glm::normalize(glm::dvec3(c.world[2]))), 0.0, 1e-9)
          << c.name;
    }
  }
}

TEST(Mtex, TranslationIsDropped) {
  CameraPose a, b;
  b.world = glm::translate(glm::dmat4(1.0), glm::dvec3(1e7, -1e7, 1e7));
  const CameraMatrices ma = cameraMatrices(a, 640, 480, true), mb = cameraMatrices(b, 640, 480, true);
  for (double x : {-1.0, 0.3, 1.0})
    for (double y : {-1.0, 0.7, 1.0}) EXPECT_NEAR(glm::length(mtexDirection(ma, x, y) - mtexDirection(mb, x, y)), 0.0, 1e-12);
}

TEST(Mtex, OrthographicLooksAlongForward) {
  CameraPose pose;
  pose.camera.type = Camera::Type::Orthographic;
  pose.camera.xmag = pose.camera.ymag = 2.0;
  pose.camera.znear = 0.1;
  pose.camera.zfar = 10.0;
  pose.world = glm::rotate(glm::dmat4(1.0), glm::radians(90.0), glm::dvec3(0, 1, 0));  // looks toward -X
  const CameraMatrices m = cameraMatrices(pose, 256, 256, true);
  for (double x : {-1.0, 1.0})
    for (double y : {-1.0, 1.0}) EXPECT_NEAR(glm::length(mtexDirection(m, x, y) - glm::dvec3(-1, 0, 0)), 0.0, 1e-12);
}

TEST(AutoCamera, FramesTheBoundingSphere) {
  BoundingSphere s;
  s.center = glm::dvec3(1.0, 2.0, -3.0);
  s.radius = 2.0;
  s.empty = false;
  for (double aspect : {1.0, 2.0, 0.5}) {
    const CameraPose p = autoCamera(s, aspect);
    const glm::dvec3 eye(p.world[3]);
    EXPECT_DOUBLE_EQ(eye.x, 1.0);
    EXPECT_DOUBLE_EQ(eye.y, 2.0);
    const double d = eye.z - s.center.z;
    // The sphere subtends the narrower half-angle divided by the 5 % margin.
    const double half_y = glm::radians(22.5), half_x = std::atan(std::tan(half_y) * aspect);
    EXPECT_NEAR(std::asin(s.radius * 1.05 / d), std::min(half_x, half_y), 1e-12) << aspect;
    EXPECT_NEAR(p.camera.znear, std::max(d - 3.0, d / 1000.0), 1e-12);
    EXPECT_NEAR(p.camera.zfar, d + 3.0, 1e-12);
  }
}

}  // namespace
}  // namespace gp
