// The floor of the GL stages here (docs/performance.md): what a program that does nothing
// else costs for each. One run prints, as JSON, the milliseconds of: creating the headless
// context (OSMesa, llvmpipe), compiling and linking a trivial program (one constant colour)
// and drawing one triangle with it, clearing a SIZE x SIZE RGBA8 framebuffer and finishing,
// and reading it back.
//   gl_floor_bench [SIZE]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "gl/gl.h"
#include "platform/headless_context.h"
#include "render/offscreen.h"
#include "render/renderer.h"

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
}  // namespace

int main(int argc, char** argv) {
  const int size = argc > 1 ? std::atoi(argv[1]) : 512;
  std::string err;
  auto t = Clock::now();
  auto ctx = gp::createHeadlessContext("osmesa", &err);
  if (!ctx) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 3;
  }
  const double context_ms = msSince(t);
  gp::OffscreenTarget target;
  if (!target.create(size, size, 0, &err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 3;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, target.drawFramebuffer());
  glViewport(0, 0, size, size);
  t = Clock::now();
  const GLuint p = gp::linkProgram("#version 330 core\nvoid main() { gl_Position = vec4(float(gl_VertexID % 2), float(gl_VertexID / 2), 0.0, 1.0); }\n",
                                   "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0, 0.5, 0.25, 1.0); }\n", &err);
  if (!p) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 3;
  }
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glUseProgram(p);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glFinish();
  const double shader_ms = msSince(t);
  t = Clock::now();
  glClearColor(0.2f, 0.3f, 0.4f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glFinish();
  const double clear_ms = msSince(t);
  t = Clock::now();
  std::vector<uint8_t> px(size_t(size) * size_t(size) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target.drawFramebuffer());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  const double readback_ms = msSince(t);
  std::printf("{\"size\": %d, \"gl_context\": %.3f, \"trivial_shader\": %.3f, \"clear\": %.3f, \"readback\": %.3f}\n", size,
              context_ms, shader_ms, clear_ms, readback_ms);
  std::fflush(stdout);
  _Exit(0);
}
