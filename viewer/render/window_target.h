// The window's GL work that is not the renderer's: reading the window's own framebuffer for
// a screenshot, the texture that holds the picture at rest, the blit to the window, and the
// context's limits, finish and error state for the front ends. The app files call these and
// never GL itself (tests/boundaries/check_boundaries.sh checks it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gl/objects.h"

namespace gp {

// The context's size limits, for the sampling of `render` (main.cpp's sampling()).
struct ContextLimits {
  int renderbuffer_size = 0;  // GL_MAX_RENDERBUFFER_SIZE
  int texture_size = 0;  // GL_MAX_TEXTURE_SIZE
  int viewport_width = 0, viewport_height = 0;  // GL_MAX_VIEWPORT_DIMS
  int samples = 0;  // GL_MAX_SAMPLES
};
ContextLimits contextLimits();  // needs a current context

// Waits until every command so far has executed (glFinish): timings count the work where
// it is asked for.
void finishRendering();
// The context's pending error code (0 = none), cleared as it is read.
unsigned takeRenderError();

// Which buffer of the window's default framebuffer a read sees: the front one (the frame
// just presented, after the swap) or the back one (before it).
enum class WindowBuffer { Front,
                          Back };

// Reads width x height RGBA8 pixels of the window's framebuffer, top row first. Empty + `err`
// on a GL error.
std::vector<uint8_t> readWindowPixels(WindowBuffer buffer, int width, int height, std::string* err);

// Clears framebuffer `fbo` (0 = the window's) to the opaque grey `grey` and leaves 0 bound.
void clearToGrey(unsigned fbo, float grey);

// Leaves the window's framebuffer (0) bound, for drawing and reading.
void bindWindowFramebuffer();

// Blits width x height pixels of framebuffer `fbo` to the window's back buffer.
void blitToWindow(unsigned fbo, int width, int height);

// The picture at rest: an RGBA8 texture of the window's size behind a framebuffer that
// blitToWindow reads.
class StillPicture {
 public:
  // Uploads `top_row_first` (width x height RGBA8; nullptr: an empty picture to clear) into
  // the texture. False + `err` when the framebuffer is incomplete. Needs a current context.
  bool upload(const uint8_t* top_row_first, int width, int height, std::string* err);
  unsigned framebuffer() const { return fbo_.id(); }

 private:
  gl::Texture tex_;
  gl::Framebuffer fbo_;
};

}  // namespace gp
