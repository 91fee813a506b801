// The cube-map orientation test of conventions.md, through the production renderer: a cube
// map of six solid colours (upper half full value, lower half half value, a white 16x16
// notch in each face's top-left corner; tests/data/orientation/README.md).
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "gl_support.h"
#include "orientation_cases.h"

namespace gp {
namespace {

using test::kFace;

// Which face a pixel shows, by which channels are lit (the hue), -1 for none (the white
// notch lights all three). `upper`: full value (upper half) rather than half value; a pixel
// on the split between the halves blends the two and counts as neither.
int faceOf(const uint8_t* p, bool* upper, bool* split = nullptr) {
  const int mx = std::max({int(p[0]), int(p[1]), int(p[2])});
  if (mx < 60) return -1;
  const glm::ivec3 on(p[0] > mx / 2, p[1] > mx / 2, p[2] > mx / 2);
  *upper = mx > 230;
  if (split) *split = mx >= 150 && mx <= 230;
  for (int f = 0; f < 6; ++f)
    if (on == kFace[f] / 255) return f;
  return -1;
}

// A narrow camera (1 degree) at the origin looking along `dir`, with `up` as its up vector.
CameraPose lookAlong(glm::dvec3 dir, glm::dvec3 up) { return test::lookAlong(glm::dvec3(0.0), dir, up, 1.0, 10.0); }

class Orientation : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(test::ensureContext());
    scene_ = test::loadSource("tests/data/orientation/orientation.gltf");
    scene_.instances.clear();  // background only: the sphere would cover the view
  }
  int background(glm::dvec3 dir, glm::dvec3 up, bool* upper, int* r = nullptr) {
    RenderSettings s = test::worksheetSettings();
    s.part = 2;
    std::string err;
    test::Pixels px = test::render(scene_, s, lookAlong(dir, up), 16, 16, &err);
    EXPECT_TRUE(err.empty()) << err;
    if (px.rgba.empty()) return -2;
    if (r) *r = px.at(8, 8)[0];
    return faceOf(px.at(8, 8), upper);
  }
  Scene scene_;
};

// conventions.md: d is looked up as (-d.x, d.y, d.z); the px image is what you see looking
// toward world -X.
TEST_F(Orientation, AxisDirectionsLandOnFaceCentres) {
  for (const auto& c : test::kAxisCases) {
    bool upper = false;
    // Face centres lie on the split between the full and the half-value halves.
    EXPECT_EQ(background(c.dir, c.up, &upper), c.face) << "direction " << c.dir.x << "," << c.dir.y << "," << c.dir.z;
  }
}

TEST_F(Orientation, TowardPlusYIsTheUpperHalfOfSideFaces) {
  const glm::dvec3 sides[4] = {{-1, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, -1}};
  const int faces[4] = {0, 1, 4, 5};
  for (int i = 0; i < 4; ++i) {
    bool upper = false;
    EXPECT_EQ(background(sides[i] + glm::dvec3(0, 0.2, 0), {0, 1, 0}, &upper), faces[i]);
    EXPECT_TRUE(upper) << "face " << faces[i] << " slightly up";
    EXPECT_EQ(background(sides[i] - glm::dvec3(0, 0.2, 0), {0, 1, 0}, &upper), faces[i]);
    EXPECT_FALSE(upper) << "face " << faces[i] << " slightly down";
  }
}

TEST_F(Orientation, TopEdgeOfPyFacesMinusZ) {
  bool upper = false;
  // Looking up, tilted toward -Z: the upper half (rows near the top edge) of py.
  EXPECT_EQ(background({0, 1, -0.2}, {0, 0, -1}, &upper), 2);
  EXPECT_TRUE(upper);
  EXPECT_EQ(background({0, 1, 0.2}, {0, 0, -1}, &upper), 2);
  EXPECT_FALSE(upper);
}

TEST_F(Orientation, NotchMarksTheTopLeftCornerOfPx) {
  // The px image's top-left corner: rows near -Z? Derive from the rule: looking toward -X,
  // image left is world -Z... the view's left; the notch lies up and to the left.
  bool upper = false;
  int red = 0;
  // Up-left of the px face centre, seen looking toward -X with +Y up: -X view has +Z on the left.
  const int f = background(glm::normalize(glm::dvec3(-1, 0.9, 0.9)), {0, 1, 0}, &upper, &red);
  EXPECT_EQ(f, -1) << "expected the white notch";
  EXPECT_GE(red, 250);
}

// A mirror sphere seen from +Z reflects what is behind the camera (+Z: pz, blue) at its
// centre; seen from -Z it reflects nz (yellow).
TEST(OrientationMirror, CentreReflectsBehindTheCamera) {
  ASSERT_TRUE(test::ensureContext());
  Scene scene = test::loadSource("tests/data/orientation/orientation.gltf");
  for (int side : {1, -1}) {
    CameraPose pose;
    pose.camera.yfov = glm::radians(30.0);
    pose.camera.znear = 0.1;
    pose.camera.zfar = 100.0;
    pose.world = glm::inverse(glm::lookAt(glm::dvec3(0, 0, 4.0 * side), glm::dvec3(0.0), glm::dvec3(0, 1, 0)));
    RenderSettings s = test::worksheetSettings();
    s.part = 3;
    std::string err;
    test::Pixels px = test::render(scene, s, pose, 64, 64, &err);
    ASSERT_TRUE(err.empty()) << err;
    bool upper = false;
    // Just above the centre: the reflection goes back and slightly up (upper half).
    EXPECT_EQ(faceOf(px.at(32, 28), &upper), side > 0 ? 4 : 5) << "camera at z = " << 4 * side;
    EXPECT_TRUE(upper);
    // Toward the right of the ball the reflection turns sideways: seen from +Z, toward
    // world +X, which is the nx face; seen from -Z, toward world -X, the px face.
    EXPECT_EQ(faceOf(px.at(32 + 20, 28), &upper), side > 0 ? 1 : 0);
    // At the silhouette the reflection grazes forward: the background behind the ball.
    EXPECT_EQ(faceOf(px.at(32 + 30, 28), &upper), side > 0 ? 5 : 4);
  }
}

}  // namespace
}  // namespace gp
