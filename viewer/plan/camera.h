// Camera matrices in double precision. No GL calls.
#pragma once

#include "scene.h"

namespace gp {

// A camera and its pose: the world matrix of the node that carries it.
struct CameraPose {
  Camera camera;
  glm::dmat4 world{1.0};
};

struct CameraMatrices {
  glm::dvec3 eye{0.0};  // world position of the eye (translation of the pose)
  glm::dmat4 view{1.0};  // inverse of the camera node's world matrix
  glm::dmat4 view_rel{1.0};  // view with the eye at the origin: view * translate(eye)
  glm::dmat4 proj{1.0};  // projection (reversed-Z [0,1] depth, or OpenGL [-1,1])
  glm::dmat4 mtex{1.0};  // M_tex = R^-1 * P^-1: clip position -> world direction
  bool reversed_z = true;
};

// The projection of `camera` for a viewport of `aspect` = width / height.
// reversed_z: depth 1 at the near plane, 0 at the far plane (glClipControl ZERO_TO_ONE);
// otherwise OpenGL's [-1, 1] convention. zfar = 0 gives an infinite far plane.
glm::dmat4 projectionMatrix(const Camera& camera, double aspect, bool reversed_z);

// View, projection and M_tex for a posed camera and a viewport size in pixels.
// M_tex uses inverse(mat3(view)) (never transposed, never re-orthonormalised); for an
// orthographic camera it maps every clip position to the camera's forward axis.
CameraMatrices cameraMatrices(const CameraPose& pose, int width, int height, bool reversed_z);

// The auto camera of conventions.md: looks at the bounding sphere's centre along -Z from
// the +Z side, yfov 45 degrees, at the distance where the sphere fills the narrower field
// of view with a 5 % margin; near = d - 1.5 r (at least d / 1000), far = d + 1.5 r.
CameraPose autoCamera(const BoundingSphere& bounds, double aspect);

}  // namespace gp

namespace gp {

struct NamedPose {
  CameraPose pose;
  std::string label;  // "auto" or "cameras[N]"
  int index = -1;  // glTF camera index, -1 for auto
};

// The cameras `request` names for `scene` ("" = the scene's first camera node, else auto;
// "auto"; "all" = every glTF camera of the scene; or an index). False + `err` when the
// index is not a camera of the scene.
bool selectCameras(const Scene& scene, const std::string& request, double aspect,
                   std::vector<NamedPose>* out, std::string* err);

}  // namespace gp
