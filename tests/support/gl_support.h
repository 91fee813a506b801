// Test support: one OSMesa context for the whole gl test binary, and a helper that
// renders a scene to RGBA8 pixels with the production renderer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/camera.h"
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
