// The window's orbit camera: round trip from a pose, orbit/pan/dolly directions, framing,
// clip planes, and the C/R/resize behaviour of ViewCamera. No window needed.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "window/view_orbit.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double eps, const char* what) {
  EXPECT_NEAR(a.x, b.x, eps) << what;
  EXPECT_NEAR(a.y, b.y, eps) << what;
  EXPECT_NEAR(a.z, b.z, eps) << what;
}

void expectMatNear(const glm::dmat4& a, const glm::dmat4& b, double eps) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], eps) << "column " << c << " row " << r;
}

glm::dvec3 eyeOf(const Orbit& o) { return glm::dvec3(orbitWorld(o)[3]); }
glm::dvec3 forwardOf(const Orbit& o) { return -glm::dvec3(orbitWorld(o)[2]); }

// Window pixel (x right, y down) where world point p lands.
glm::dvec2 project(const CameraPose& pose, const glm::dvec3& p, int w, int h) {
  const CameraMatrices m = cameraMatrices(pose, w, h, true);
  const glm::dvec4 clip = m.proj * m.view * glm::dvec4(p, 1.0);
  const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  return {(ndc.x + 1.0) * 0.5 * w, (1.0 - ndc.y) * 0.5 * h};
}

TEST(ViewOrbit, FromPoseReproducesARolledPose) {
  CameraPose pose;
  pose.world = glm::translate(glm::dmat4(1.0), glm::dvec3(1.5, -2.0, 7.0)) *
               glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(0.2, 1.0, 0.4)));
  const glm::dvec3 pivot(0.3, 0.1, -0.5);
  const Orbit o = orbitFromPose(pose, pivot, 1e-3);
  expectMatNear(orbitWorld(o), pose.world, 1e-12);
  // The target is the point of the forward axis nearest the pivot.
  const glm::dvec3 fwd = -glm::normalize(glm::dvec3(pose.world[2]));
  EXPECT_NEAR(glm::dot(pivot - o.target, fwd), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(o.target - glm::dvec3(pose.world[3])), o.distance, 1e-12);
}

TEST(ViewOrbit, PivotBehindTheEyeKeepsTheMinimumDistance) {
  CameraPose pose;  // at the origin looking along -Z; the pivot is behind it
  const Orbit o = orbitFromPose(pose, glm::dvec3(0.0, 0.0, 4.0), 0.25);
  EXPECT_DOUBLE_EQ(o.distance, 0.25);
  expectNear(o.target, glm::dvec3(0.0, 0.0, -0.25), 1e-12, "target ahead of the eye");
}

TEST(ViewOrbit, YawMovesTheEyeAroundTheTargetTowardMinusX) {
  Orbit o;
  o.target = glm::dvec3(1.0, 2.0, 3.0);
  o.distance = 5.0;
  orbitRotate(&o, kPi / 2.0, 0.0);
  expectNear(eyeOf(o), o.target + glm::dvec3(-5.0, 0.0, 0.0), 1e-12, "eye after a quarter turn");
  expectNear(forwardOf(o), glm::dvec3(1.0, 0.0, 0.0), 1e-12, "still looking at the target");
  expectNear(glm::dvec3(orbitWorld(o)[1]), glm::dvec3(0.0, 1.0, 0.0), 1e-12, "up stays +Y");
}

TEST(ViewOrbit, PitchRaisesTheEyeAndStopsAtThePole) {
  Orbit o;
  o.distance = 2.0;
  orbitRotate(&o, 0.0, kPi / 4.0);
  const glm::dvec3 e = eyeOf(o);
  EXPECT_NEAR(e.y, 2.0 * std::sin(kPi / 4.0), 1e-12);
  EXPECT_NEAR(e.z, 2.0 * std::cos(kPi / 4.0), 1e-12);
  expectNear(forwardOf(o), glm::normalize(-e), 1e-12, "looking at the target");
  // Another 3/4 turn would tip the camera over the top: the pitch is refused, up stays up.
  const glm::dquat before = o.orientation;
  orbitRotate(&o, 0.0, 3.0 * kPi / 4.0);
  EXPECT_GE((o.orientation * glm::dvec3(0.0, 1.0, 0.0)).y, 0.0);
  EXPECT_NEAR(glm::dot(o.orientation, before), 1.0, 1e-12);
}

TEST(ViewOrbit, PanKeepsThePointUnderTheCursor) {
  for (const bool ortho : {false, true}) {
    SCOPED_TRACE(ortho ? "orthographic" : "perspective");
    CameraPose pose;
    pose.camera.type = ortho ? Camera::Type::Orthographic : Camera::Type::Perspective;
    pose.camera.yfov = glm::radians(50.0);
    pose.camera.ymag = 1.7;
    pose.camera.znear = 0.1;
    pose.camera.zfar = 100.0;
    pose.world = glm::translate(glm::dmat4(1.0), glm::dvec3(2.0, 1.0, 6.0)) *
                 glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0.0, 1.0, 0.0));
    Orbit o = orbitFromPose(pose, glm::dvec3(0.0), 1e-3);
    const glm::dvec3 p = o.target;
    const int w = 400, h = 300;
    const glm::dvec2 before = project(pose, p, w, h);
    EXPECT_NEAR(before.x, 200.0, 1e-9);
    EXPECT_NEAR(before.y, 150.0, 1e-9);
    orbitPan(&o, pose.camera, 40.0, -30.0, h);  // cursor 40 px right and 30 px up
    pose.world = orbitWorld(o);
    const glm::dvec2 after = project(pose, p, w, h);
    EXPECT_NEAR(after.x, 240.0, 1e-6);
    EXPECT_NEAR(after.y, 120.0, 1e-6);
  }
}

TEST(ViewOrbit, DollyScalesTheDistanceOnly) {
  Orbit o;
  o.target = glm::dvec3(0.5, 0.0, 0.0);
  o.distance = 10.0;
  orbitRotate(&o, 0.3, 0.2);
  const glm::dvec3 dir = glm::normalize(eyeOf(o) - o.target);
  orbitDolly(&o, 1.0, 1e-3);
  EXPECT_NEAR(o.distance, 9.0, 1e-12);
  orbitDolly(&o, -2.0, 1e-3);
  EXPECT_NEAR(o.distance, 10.0 / 0.9, 1e-12);
  expectNear(glm::normalize(eyeOf(o) - o.target), dir, 1e-12, "same direction");
  orbitDolly(&o, 1000.0, 0.5);
  EXPECT_DOUBLE_EQ(o.distance, 0.5);
}

TEST(ViewOrbit, FrameFromTheFrontIsTheAutoCamera) {
  BoundingSphere b;
  b.center = glm::dvec3(1.0, 2.0, 3.0);
  b.radius = 2.0;
  b.empty = false;
  for (const double aspect : {16.0 / 9.0, 9.0 / 16.0, 1.0}) {
    SCOPED_TRACE(aspect);
    const CameraPose autocam = autoCamera(b, aspect);
    Orbit o;
    o.target = glm::dvec3(-4.0, 0.0, 0.0);
    o.distance = 50.0;
    Camera c = autocam.camera;
    orbitFrame(&o, &c, b, aspect);
    expectMatNear(orbitWorld(o), autocam.world, 1e-12);
    // From another direction the distance is the same and the target is the centre.
    orbitRotate(&o, 1.0, 0.5);
    orbitPan(&o, c, 25.0, 10.0, 300);
    orbitFrame(&o, &c, b, aspect);
    expectNear(o.target, b.center, 1e-12, "target");
    EXPECT_NEAR(glm::length(eyeOf(o) - b.center), glm::length(glm::dvec3(autocam.world[3]) - b.center), 1e-12);
  }
}

TEST(ViewOrbit, ClipPlanesContainTheScene) {
  BoundingSphere b;
  b.center = glm::dvec3(0.0, 1.0, 0.0);
  b.radius = 3.0;
  b.empty = false;
  Orbit o;
  o.target = b.center;
  for (const double d : {20.0, 4.0, 1.0}) {
    o.distance = d;
    Camera c;
    c.zfar = 1.0;
    orbitClipPlanes(o, b, &c);
    EXPECT_GT(c.znear, 0.0);
    EXPECT_LE(c.znear, std::max(d - b.radius, d / 1000.0) + 1e-12);
    EXPECT_GE(c.zfar, d + b.radius);
    Camera infinite;
    infinite.zfar = 0.0;
    orbitClipPlanes(o, b, &infinite);
    EXPECT_EQ(infinite.zfar, 0.0) << "an infinite far plane stays infinite";
  }
}

// A scene of one mesh (a box of corners +-1 around (0, 0, -2)) and two posed cameras.
Scene twoCameraScene() {
  Scene s;
  Mesh m;
  Primitive p;
  for (int i = 0; i < 8; ++i)
    p.positions.push_back(glm::vec3(i & 1 ? 1.f : -1.f, i & 2 ? 1.f : -1.f, (i & 4 ? 1.f : -1.f) - 2.f));
  p.normals.assign(8, glm::vec3(0.f, 0.f, 1.f));
  m.primitives.push_back(p);
  s.meshes.push_back(m);
  s.instances.push_back(MeshInstance{0, 0, glm::dmat4(1.0)});
  Camera c0, c1;
  c1.yfov = 0.5;
  s.cameras = {c0, c1};
  s.camera_instances.push_back(CameraInstance{0, 1, glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, 5))});
  s.camera_instances.push_back(CameraInstance{1, 2, glm::translate(glm::dmat4(1.0), glm::dvec3(3, 0, 5))});
  return s;
}

TEST(ViewCamera, CycleVisitsTheGltfCamerasThenAuto) {
  const Scene s = twoCameraScene();
  ViewCamera vc;
  std::string err;
  ASSERT_TRUE(vc.select(s, "", &err)) << err;
  EXPECT_EQ(vc.label(), "cameras[0]");
  expectMatNear(vc.pose(640, 480).world, s.camera_instances[0].world, 0.0);
  vc.cycle();
  EXPECT_EQ(vc.label(), "cameras[1]");
  EXPECT_EQ(vc.pose(640, 480).camera.yfov, 0.5);
  vc.cycle();
  EXPECT_EQ(vc.label(), "auto");
  vc.cycle();
  EXPECT_EQ(vc.label(), "cameras[0]");
  ASSERT_TRUE(vc.select(s, "1", &err)) << err;
  EXPECT_EQ(vc.label(), "cameras[1]");
  EXPECT_FALSE(vc.select(s, "7", &err));
  EXPECT_NE(err.find("cameras[7]"), std::string::npos) << err;
}

TEST(ViewCamera, UnmovedAutoCameraFollowsTheAspectAndResetUndoesAMove) {
  const Scene s = twoCameraScene();
  ViewCamera vc;
  std::string err;
  ASSERT_TRUE(vc.select(s, "auto", &err)) << err;
  const BoundingSphere b = worldBoundingSphere(s);
  for (const auto& [w, h] : {std::pair{512, 512}, std::pair{1280, 400}, std::pair{300, 900}})
    expectMatNear(vc.pose(w, h).world, autoCamera(b, double(w) / h).world, 0.0);
  vc.rotate(0.3, 0.1, 512, 512);
  vc.dolly(2.0, 512, 512);
  EXPECT_TRUE(vc.moved());
  EXPECT_EQ(vc.label(), "auto (moved)");
  const glm::dvec3 eye(vc.pose(512, 512).world[3]);
  EXPECT_GT(glm::length(eye - glm::dvec3(autoCamera(b, 1.0).world[3])), 0.1);
  // The projection is the auto camera's, its near and far still around the scene.
  const CameraPose moved = vc.pose(512, 512);
  const double d = glm::length(eye - b.center);
  EXPECT_LE(moved.camera.znear, d - b.radius);
  EXPECT_GE(moved.camera.zfar, d + b.radius);
  vc.reset();
  EXPECT_FALSE(vc.moved());
  expectMatNear(vc.pose(512, 512).world, autoCamera(b, 1.0).world, 0.0);
}

TEST(ViewCamera, RebindKeepsTheMoveAndDropsAVanishedCamera) {
  Scene s = twoCameraScene();
  ViewCamera vc;
  std::string err;
  ASSERT_TRUE(vc.select(s, "1", &err)) << err;
  vc.pan(10.0, 0.0, 400, 400);
  const glm::dmat4 moved = vc.pose(400, 400).world;
  vc.rebind(s);  // a reload of the same file keeps the camera where the person put it
  EXPECT_EQ(vc.label(), "cameras[1] (moved)");
  expectMatNear(vc.pose(400, 400).world, moved, 0.0);
  vc.reset();
  s.camera_instances.pop_back();  // the file no longer poses camera 1
  vc.rebind(s);
  EXPECT_EQ(vc.label(), "auto");
}

}  // namespace
}  // namespace gp
