#include "window/view_orbit.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace gp {

Orbit orbitFromPose(const CameraPose& pose, const glm::dvec3& pivot, double min_distance) {
  // The columns may carry the node's scale (conventions.md keeps it in the view); the orbit
  // is rigid, so it takes only their directions.
  glm::dmat3 r(glm::normalize(glm::dvec3(pose.world[0])), glm::normalize(glm::dvec3(pose.world[1])),
               glm::normalize(glm::dvec3(pose.world[2])));
  Orbit o;
  o.orientation = glm::normalize(glm::quat_cast(r));
  const glm::dvec3 eye(pose.world[3]);
  const glm::dvec3 forward = -r[2];
  o.distance = std::max(glm::dot(pivot - eye, forward), min_distance);
  o.target = eye + forward * o.distance;
  return o;
}

glm::dmat4 orbitWorld(const Orbit& o) {
  glm::dmat4 m = glm::mat4_cast(o.orientation);
  m[3] = glm::dvec4(o.target + o.orientation * glm::dvec3(0.0, 0.0, o.distance), 1.0);
  return m;
}

void orbitRotate(Orbit* o, double yaw, double pitch) {
  const glm::dquat turned = glm::angleAxis(-yaw, glm::dvec3(0.0, 1.0, 0.0)) * o->orientation;
  const glm::dquat tilted = glm::normalize(turned * glm::angleAxis(-pitch, glm::dvec3(1.0, 0.0, 0.0)));
  // Stop at the poles rather than tip over: past them a turntable's yaw would run backwards.
  const double up_before = (turned * glm::dvec3(0.0, 1.0, 0.0)).y;
  const double up_after = (tilted * glm::dvec3(0.0, 1.0, 0.0)).y;
  o->orientation = (up_before >= 0.0 && up_after < 0.0) ? glm::normalize(turned) : tilted;
}

namespace {
// World units per pixel in the plane through the target, facing the camera.
double worldPerPixel(const Orbit& o, const Camera& c, int height) {
  const double h = double(std::max(height, 1));
  if (c.type == Camera::Type::Orthographic) return 2.0 * c.ymag / h;
  return 2.0 * o.distance * std::tan(0.5 * c.yfov) / h;
}
}  // namespace

void orbitPan(Orbit* o, const Camera& camera, double dx, double dy, int height) {
  const double s = worldPerPixel(*o, camera, height);
  const glm::dvec3 right = o->orientation * glm::dvec3(1.0, 0.0, 0.0);
  const glm::dvec3 up = o->orientation * glm::dvec3(0.0, 1.0, 0.0);
  // The scene follows the cursor, so the camera moves the other way.
  o->target += (-dx * right + dy * up) * s;
}

void orbitDolly(Orbit* o, double steps, double min_distance) {
  o->distance = std::max(o->distance * std::pow(0.9, steps), min_distance);
}

void orbitFrame(Orbit* o, Camera* camera, const BoundingSphere& bounds, double aspect) {
  const double r = std::max(bounds.radius, 1e-9);
  o->target = bounds.center;
  if (camera->type == Camera::Type::Orthographic) {
    camera->ymag = r * 1.05 / std::min(1.0, aspect);
    o->distance = 3.0 * r;
    return;
  }
  const double half_y = 0.5 * camera->yfov;
  const double half = std::min(half_y, std::atan(std::tan(half_y) * aspect));
  o->distance = r * 1.05 / std::sin(half);
}

void orbitClipPlanes(const Orbit& o, const BoundingSphere& bounds, Camera* camera) {
  const glm::dvec3 eye(orbitWorld(o)[3]);
  const double r = std::max(bounds.radius, 1e-9);
  const double d = glm::length(eye - bounds.center);
  camera->znear = std::max({d - 1.5 * r, d / 1000.0, r * 1e-5});
  if (camera->zfar > 0.0 || camera->type == Camera::Type::Orthographic) camera->zfar = d + 1.5 * r;
}

bool ViewCamera::select(const Scene& scene, const std::string& request, std::string* err) {
  std::vector<NamedPose> poses;
  if (!selectCameras(scene, request == "all" ? "" : request, 1.0, &poses, err)) return false;
  rebind(scene);
  current_ = -1;
  for (size_t i = 0; i < instances_.size(); ++i)
    if (!poses.empty() && instances_[i].camera == poses.front().index) {
      current_ = int(i);
      break;
    }
  moved_ = false;
  return true;
}

void ViewCamera::rebind(const Scene& scene) {
  const int camera = current_ >= 0 ? instances_[size_t(current_)].camera : -1;
  instances_ = scene.camera_instances;
  cameras_ = scene.cameras;
  bounds_ = worldBoundingSphere(scene);
  current_ = -1;
  for (size_t i = 0; i < instances_.size() && camera >= 0; ++i)
    if (instances_[i].camera == camera) {
      current_ = int(i);
      break;
    }
}

CameraPose ViewCamera::sourcePose(double aspect) const {
  if (current_ < 0) return autoCamera(bounds_, aspect);
  const CameraInstance& ci = instances_[size_t(current_)];
  CameraPose p;
  p.camera = cameras_[size_t(ci.camera)];
  p.world = ci.world;
  return p;
}

CameraPose ViewCamera::pose(int width, int height) const {
  const double aspect = double(std::max(width, 1)) / double(std::max(height, 1));
  if (!moved_) return sourcePose(aspect);
  CameraPose p;
  p.camera = camera_;
  p.world = orbitWorld(orbit_);
  return p;
}

void ViewCamera::beginMove(int width, int height) {
  if (moved_) return;
  const double aspect = double(std::max(width, 1)) / double(std::max(height, 1));
  const CameraPose p = sourcePose(aspect);
  camera_ = p.camera;
  orbit_ = orbitFromPose(p, bounds_.center, std::max(bounds_.radius, 1e-9) * 1e-3);
  moved_ = true;
}

void ViewCamera::rotate(double yaw, double pitch, int width, int height) {
  beginMove(width, height);
  orbitRotate(&orbit_, yaw, pitch);
  orbitClipPlanes(orbit_, bounds_, &camera_);
}

void ViewCamera::pan(double dx, double dy, int width, int height) {
  beginMove(width, height);
  orbitPan(&orbit_, camera_, dx, dy, height);
  orbitClipPlanes(orbit_, bounds_, &camera_);
}

void ViewCamera::dolly(double steps, int width, int height) {
  beginMove(width, height);
  orbitDolly(&orbit_, steps, std::max(bounds_.radius, 1e-9) * 1e-3);
  orbitClipPlanes(orbit_, bounds_, &camera_);
}

void ViewCamera::frame(int width, int height) {
  beginMove(width, height);
  orbitFrame(&orbit_, &camera_, bounds_, double(std::max(width, 1)) / double(std::max(height, 1)));
  orbitClipPlanes(orbit_, bounds_, &camera_);
}

void ViewCamera::reset() { moved_ = false; }

void ViewCamera::cycle() {
  current_ = current_ + 1 < int(instances_.size()) ? current_ + 1 : -1;
  moved_ = false;
}

std::string ViewCamera::label() const {
  std::string s = current_ < 0 ? "auto" : "cameras[" + std::to_string(instances_[size_t(current_)].camera) + "]";
  return moved_ ? s + " (moved)" : s;
}

}  // namespace gp
