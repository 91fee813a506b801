#include "camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace gp {

glm::dmat4 projectionMatrix(const Camera& c, double aspect, bool reversed_z) {
  glm::dmat4 p(0.0);
  const double n = c.znear;
  if (c.type == Camera::Type::Orthographic) {
    const double f = c.zfar;
    // The viewport's aspect wins, as for perspective cameras: keep ymag.
    const double ymag = c.ymag, xmag = c.ymag * aspect;
    p[0][0] = 1.0 / xmag;
    p[1][1] = 1.0 / ymag;
    if (reversed_z) {
      p[2][2] = 1.0 / (f - n);
      p[3][2] = f / (f - n);
    } else {
      p[2][2] = -2.0 / (f - n);
      p[3][2] = -(f + n) / (f - n);
    }
    p[3][3] = 1.0;
    return p;
  }
  const double t = std::tan(0.5 * c.yfov);
  p[0][0] = 1.0 / (aspect * t);
  p[1][1] = 1.0 / t;
  p[2][3] = -1.0;
  const bool infinite = c.zfar <= 0.0 || !std::isfinite(c.zfar);
  if (reversed_z) {
    // z_ndc = n / d for an infinite far plane, else n (f - d) / (d (f - n)).
    if (infinite) {
      p[2][2] = 0.0;
      p[3][2] = n;
    } else {
      const double f = c.zfar;
      p[2][2] = n / (f - n);
      p[3][2] = n * f / (f - n);
    }
  } else {
    if (infinite) {
      p[2][2] = -1.0;
      p[3][2] = -2.0 * n;
    } else {
      const double f = c.zfar;
      p[2][2] = -(f + n) / (f - n);
      p[3][2] = -2.0 * f * n / (f - n);
    }
  }
  return p;
}

CameraMatrices cameraMatrices(const CameraPose& pose, int width, int height, bool reversed_z) {
  CameraMatrices m;
  m.reversed_z = reversed_z;
  const double aspect = double(std::max(width, 1)) / double(std::max(height, 1));
  m.eye = glm::dvec3(pose.world[3]);
  m.view = glm::inverse(pose.world);
  m.view_rel = m.view * glm::translate(glm::dmat4(1.0), m.eye);
  m.proj = projectionMatrix(pose.camera, aspect, reversed_z);
  const glm::dmat4 r_inv(glm::inverse(glm::dmat3(m.view)));
  if (pose.camera.type == Camera::Type::Orthographic) {
    // Every background ray is the forward axis: map any clip point to (0, 0, -1, 0).
    glm::dmat4 forward(0.0);
    forward[3] = glm::dvec4(0.0, 0.0, -1.0, 0.0);
    m.mtex = r_inv * forward;
  } else {
    m.mtex = r_inv * glm::inverse(m.proj);
  }
  return m;
}

CameraPose autoCamera(const BoundingSphere& bounds, double aspect) {
  CameraPose pose;
  pose.camera.type = Camera::Type::Perspective;
  pose.camera.name = "auto";
  pose.camera.yfov = glm::radians(45.0);
  const double half_y = 0.5 * pose.camera.yfov;
  const double half_x = std::atan(std::tan(half_y) * aspect);
  const double half = std::min(half_y, half_x);
  const double r = std::max(bounds.radius, 1e-9);
  const double d = r * 1.05 / std::sin(half);
  pose.camera.znear = std::max(d - 1.5 * r, d / 1000.0);
  pose.camera.zfar = d + 1.5 * r;
  pose.world = glm::translate(glm::dmat4(1.0), bounds.center + glm::dvec3(0.0, 0.0, d));
  return pose;
}

}  // namespace gp

namespace gp {

bool selectCameras(const Scene& scene, const std::string& request, double aspect,
                   std::vector<NamedPose>* out, std::string* err) {
  out->clear();
  auto posed = [&](const CameraInstance& ci) {
    NamedPose np;
    np.pose.camera = scene.cameras[size_t(ci.camera)];
    np.pose.world = ci.world;
    np.label = "cameras[" + std::to_string(ci.camera) + "]";
    np.index = ci.camera;
    return np;
  };
  auto automatic = [&]() {
    NamedPose np;
    np.pose = autoCamera(worldBoundingSphere(scene), aspect);
    np.label = "auto";
    out->push_back(np);
  };
  if (request == "auto" || (request.empty() && scene.camera_instances.empty())) {
    automatic();
  } else if (request.empty()) {
    out->push_back(posed(scene.camera_instances.front()));
  } else if (request == "all") {
    for (const auto& ci : scene.camera_instances) out->push_back(posed(ci));
    if (out->empty()) automatic();
  } else {
    const int n = std::stoi(request);
    for (const auto& ci : scene.camera_instances)
      if (ci.camera == n) out->push_back(posed(ci));
    if (out->empty()) {
      *err = "cameras[" + request + "]: " +
             (size_t(n) < scene.cameras.size() ? "no node of the scene uses this camera"
                                               : "no such camera (the file has " +
                                                     std::to_string(scene.cameras.size()) + ")");
      return false;
    }
  }
  return true;
}

}  // namespace gp
