#include "gl_support.h"

#include <gtest/gtest.h>

#include <memory>

#include <glm/gtc/matrix_transform.hpp>

#include "loader.h"
#include "platform/osmesa_context.h"
#include "render/offscreen.h"

namespace gp::test {

bool ensureContext() {
  static std::unique_ptr<OsmesaContext> ctx;
  static bool ok = false;
  if (!ctx) {
    ctx = std::make_unique<OsmesaContext>();
    std::string err;
    ok = ctx->create(&err);
    if (!ok) ADD_FAILURE() << err;
  }
  return ok;
}

Pixels render(const Scene& scene, const RenderSettings& settings, const CameraPose& pose, int width,
              int height, std::string* err) {
  Pixels px;
  if (!ensureContext()) return px;
  Renderer renderer;
  OffscreenTarget target;
  if (!renderer.init(err) || !renderer.setScene(scene, settings, err) ||
      !target.create(width, height, 0, err))
    return px;
  renderer.draw(cameraMatrices(pose, width, height, renderer.reversedZ()), target.drawFramebuffer(),
                width, height);
  px.width = width;
  px.height = height;
  px.rgba = target.readRgba();
  return px;
}

#ifdef GP_RENDER_HOOKS
Audit renderAudit(const Scene& scene, RenderSettings settings, const CameraPose& pose, int w, int h, AuditOutput out,
                  Renderer* keep) {
  Audit a;
  if (!ensureContext()) return a;
  settings.audit = out;
  Renderer local;
  Renderer& renderer = keep ? *keep : local;
  OffscreenTarget target;
  std::string err;
  if (!renderer.init(&err) || !renderer.setScene(scene, settings, &err) || !target.createAudit(w, h, &err)) {
    ADD_FAILURE() << err;
    return a;
  }
  renderer.draw(cameraMatrices(pose, w, h, renderer.reversedZ()), target.drawFramebuffer(), w, h);
  a.width = w;
  a.height = h;
  a.px = target.readRgbaFloat();
  glFinish();
  return a;
}
#endif

CameraPose orthoFront(double half) {
  CameraPose pose;
  pose.camera.type = Camera::Type::Orthographic;
  pose.camera.ymag = pose.camera.xmag = half;
  pose.camera.znear = 0.1;
  pose.camera.zfar = 10.0;
  pose.world = glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, 3));
  return pose;
}

Scene loadSource(const std::string& relative_path, const std::string& env) {
  Scene scene;
  LoadError e;
  LoadOptions o;
  o.env = env;
  if (!loadScene(std::string(GP_SOURCE_DIR) + "/" + relative_path, o, &scene, &e))
    ADD_FAILURE() << e.message;
  return scene;
}

}  // namespace gp::test
