// The headless half of the viewer benchmark: the OSMesa render loop of the same scene,
// camera and size as the window, one glFinish per frame, so the two frame times compare.
// Usage: viewer_headless_bench SCENE WxH FRAMES [--part N]
// Prints one JSON object: median, min and max frame time in ms after 10 warm-up frames.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "gl/gl.h"
#include "loader.h"
#include "platform/osmesa_context.h"
#include "render/offscreen.h"
#include "render/renderer.h"

using namespace gp;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: viewer_headless_bench SCENE WxH FRAMES [--part N]\n");
    return 1;
  }
  int w = 0, h = 0;
  if (std::sscanf(argv[2], "%dx%d", &w, &h) != 2 || w < 1 || h < 1) return 1;
  const int frames = std::max(1, std::atoi(argv[3]));
  RenderSettings rs;
  for (int i = 4; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--part") rs.part = std::atoi(argv[++i]);
  rs.background.mode = rs.part == 1 ? BackgroundMode::Color : BackgroundMode::Env;

  Scene scene;
  LoadError le;
  if (!loadScene(argv[1], LoadOptions{}, &scene, &le)) {
    std::fprintf(stderr, "%s\n", le.message.c_str());
    return 2;
  }
  OsmesaContext ctx;
  Renderer renderer;
  OffscreenTarget target;
  std::string err;
  if (!ctx.create(&err) || !renderer.init(&err) || !renderer.setScene(scene, rs, &err) ||
      !target.create(w, h, 0, &err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 3;
  }
  std::vector<NamedPose> poses;
  if (!selectCameras(scene, "", double(w) / h, &poses, &err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  const CameraMatrices cam = cameraMatrices(poses.front().pose, w, h, renderer.reversedZ());
  using Clock = std::chrono::steady_clock;
  const int warmup = 10;
  std::vector<double> ms;
  for (int f = 0; f < frames + warmup; ++f) {
    const auto t = Clock::now();
    renderer.draw(cam, target.drawFramebuffer(), w, h);
    glFinish();
    const double dt = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    if (f >= warmup) ms.push_back(dt);
  }
  std::sort(ms.begin(), ms.end());
  const size_t n = ms.size();
  const double median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  std::printf(
      "{\"frames\": %zu, \"width\": %d, \"height\": %d, \"frame_ms_median\": %.3f, "
      "\"frame_ms_min\": %.3f, \"frame_ms_max\": %.3f, \"renderer\": \"%s\"}\n",
      n, w, h, median, ms.front(), ms.back(), ctx.description().c_str());
  return 0;
}
