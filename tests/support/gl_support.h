// Test support: one OSMesa context for the whole gl test binary, and helpers that render a
// scene with the production renderer, to RGBA8 pixels or to the RGBA32F audit target.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gl/gl.h"
#include "plan/camera.h"
#include "render/renderer.h"

namespace gp::test {

// Makes the shared context current (created on first use). Fails the test when none exists.
bool ensureContext();

struct Pixels {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // top row first
  const uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

// Renders `scene` with `settings` through `pose` at width x height (no multisampling).
Pixels render(const Scene& scene, const RenderSettings& settings, const CameraPose& pose, int width,
              int height, std::string* err);

#ifdef GP_RENDER_HOOKS
// The numerics audit (docs/numerics.md): the renderer's test build only (gp_audit_tests).
// The audit output (RenderSettings::audit) of a render: reflection directions or the linear
// colour before the clamp and encode.
struct Audit {
  int width = 0, height = 0;
  std::vector<float> px;  // RGBA32F, top row first
  glm::vec4 at(int x, int y) const {
    const float* p = &px[(size_t(y) * size_t(width) + size_t(x)) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  glm::dvec3 dir(int x, int y) const { return glm::dvec3(glm::vec3(at(x, y))); }
  bool covered(int x, int y) const { return at(x, y).w == 1.0f; }  // geometry, not the clear
  // NaN and Inf values among the RGB channels.
  int nonFinite() const {
    int n = 0;
    for (size_t i = 0; i < px.size(); ++i)
      if (i % 4 != 3 && !std::isfinite(px[i])) ++n;
    return n;
  }
};

// Renders `scene` with `settings` (its audit set to `out`) through `pose` into a w x h audit
// target, with `keep` when given (its uploads stay for the next call), else a renderer of its
// own. Fails the calling test on an error (then the Audit is empty).
Audit renderAudit(const Scene& scene, RenderSettings settings, const CameraPose& pose, int w, int h, AuditOutput out,
                  Renderer* keep = nullptr);
#endif

// An orthographic camera on +Z looking at the origin, half-height and half-width `half`.
CameraPose orthoFront(double half);

// The worksheet path's settings (--shading worksheet): what the tests of Parts 1-4 pin, since
// --shading auto would shade their non-mirror materials with the pbr model.
inline RenderSettings worksheetSettings() {
  RenderSettings s;
  s.shading = Shading::Worksheet;
  return s;
}

// Loads a file relative to the source tree; fails the calling test on an error.
Scene loadSource(const std::string& relative_path, const std::string& env = "");

}  // namespace gp::test
