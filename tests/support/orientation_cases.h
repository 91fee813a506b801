// Test support: what the orientation test scene (tests/data/orientation) must show, shared
// by the GL test (tests/gl/orientation_test.cpp) and the CPU reference's
// (tests/unit/reference_renderer_test.cpp), and the narrow camera both look with.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "plan/camera.h"

namespace gp::test {

// Face colours at full value, in GL face order px nx py ny pz nz.
inline const glm::ivec3 kFace[6] = {{255, 0, 0}, {0, 255, 255}, {0, 255, 0}, {255, 0, 255}, {0, 0, 255}, {255, 255, 0}};

// conventions.md: each axis direction, looked along with `up` as the view's up, lands on the
// centre of `face` (d is looked up as (-d.x, d.y, d.z): px is what you see toward world -X).
struct AxisCase {
  glm::dvec3 dir, up;
  int face;
};
inline const AxisCase kAxisCases[6] = {
    {{-1, 0, 0}, {0, 1, 0}, 0},
    {{1, 0, 0}, {0, 1, 0}, 1},
    {{0, 1, 0}, {0, 0, -1}, 2},
    {{0, -1, 0}, {0, 0, 1}, 3},
    {{0, 0, 1}, {0, 1, 0}, 4},
    {{0, 0, -1}, {0, 1, 0}, 5},
};

// A camera at `eye` looking along `dir` with `up` as its up vector: vertical field of view
// `yfov_deg`, near plane 0.01, far plane `zfar`.
inline CameraPose lookAlong(glm::dvec3 eye, glm::dvec3 dir, glm::dvec3 up, double yfov_deg, double zfar) {
  CameraPose pose;
  pose.camera.yfov = glm::radians(yfov_deg);
  pose.camera.znear = 0.01;
  pose.camera.zfar = zfar;
  pose.world = glm::inverse(glm::lookAt(eye, eye + dir, up));
  return pose;
}

}  // namespace gp::test
