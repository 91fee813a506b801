// The window's camera: a glTF camera or the auto camera, which the person can orbit,
// pan, dolly, frame and reset. Plain math in double precision; no GL, no GLFW.
#pragma once

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "plan/camera.h"

namespace gp {

// An orbit around a target point: the eye sits at target + orientation * (0, 0, distance)
// and looks along the orientation's -Z, so a pose with roll keeps its roll.
struct Orbit {
  glm::dvec3 target{0.0};
  double distance = 1.0;
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  // camera-to-world rotation (w, x, y, z)
};

// The orbit that reproduces `pose`: the target is the point of the forward axis nearest to
// `pivot` (the scene centre), at least `min_distance` ahead of the eye. Scale in the pose
// is dropped (the orbit's pose is rigid).
Orbit orbitFromPose(const CameraPose& pose, const glm::dvec3& pivot, double min_distance);

// The rigid world matrix of the eye of `orbit`.
glm::dmat4 orbitWorld(const Orbit& orbit);

// Turntable rotation: `yaw` radians about world +Y through the target, then `pitch` radians
// about the camera's own right axis. Positive yaw moves the eye toward -X from +Z (the scene
// turns right under a rightward drag); positive pitch moves the eye up.
void orbitRotate(Orbit* orbit, double yaw, double pitch);

// Moves the target (and the eye with it) in the view plane so that a point at the target's
// depth follows the cursor: dx, dy in pixels (y down, as window coordinates), for a
// viewport `height` pixels high seen through `camera`.
void orbitPan(Orbit* orbit, const Camera& camera, double dx, double dy, int height);

// Scales the distance by 0.9^steps (positive steps = scroll up = closer), never below
// `min_distance`.
void orbitDolly(Orbit* orbit, double steps, double min_distance);

// Looks at the centre of `bounds` from the orbit's current direction, at the distance of the
// auto camera (the sphere fills the narrower field of view with a 5 % margin). An
// orthographic `camera` gets ymag so that the sphere fits instead.
void orbitFrame(Orbit* orbit, Camera* camera, const BoundingSphere& bounds, double aspect);

// Near and far planes that contain `bounds` from the orbit's eye: near = max(d - 1.5 r,
// d / 1000), far = d + 1.5 r with d the eye's distance to the centre; an infinite far plane
// (zfar 0) stays infinite.
void orbitClipPlanes(const Orbit& orbit, const BoundingSphere& bounds, Camera* camera);

// The cameras the C key cycles through: the scene's posed glTF cameras, then the auto camera.
// Holds which one is current and whether the person moved it away from its own pose.
class ViewCamera {
 public:
  // Chooses the starting camera as --camera does ("" = the first camera node, else auto;
  // "auto"; or a glTF camera index). False + `err` when the index is not a camera of the scene.
  bool select(const Scene& scene, const std::string& request, std::string* err);

  // After a reload: keeps the current camera and any orbit, but falls back to the auto
  // camera when the scene no longer has the current glTF camera.
  void rebind(const Scene& scene);

  // The pose for a viewport of width x height pixels. Until the person moves the camera it is
  // exactly the glTF camera's pose, or the auto camera of this aspect (so a resize re-frames).
  CameraPose pose(int width, int height) const;

  void rotate(double yaw, double pitch, int width, int height);
  void pan(double dx, double dy, int width, int height);
  void dolly(double steps, int width, int height);
  void frame(int width, int height);  // F
  void reset();  // R: back to the camera's own pose
  void cycle();  // C: next glTF camera, then auto, then the first again

  std::string label() const;  // "auto" or "cameras[N]"
  bool moved() const { return moved_; }

 private:
  CameraPose sourcePose(double aspect) const;
  void beginMove(int width, int height);

  std::vector<CameraInstance> instances_;
  std::vector<Camera> cameras_;
  BoundingSphere bounds_;
  int current_ = -1;  // index into instances_, -1 = auto
  bool moved_ = false;
  Orbit orbit_;
  Camera camera_;  // the projection while moved
};

}  // namespace gp
