#include "window_target.h"

#include <cstring>

#include "gl/gl.h"

namespace gp {

ContextLimits contextLimits() {
  GLint rb = 0, tex = 0, samples = 0, vp[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &tex);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
  glGetIntegerv(GL_MAX_SAMPLES, &samples);
  ContextLimits l;
  l.renderbuffer_size = rb;
  l.texture_size = tex;
  l.viewport_width = vp[0];
  l.viewport_height = vp[1];
  l.samples = samples;
  return l;
}

void finishRendering() { glFinish(); }

unsigned takeRenderError() { return unsigned(glGetError()); }

std::vector<uint8_t> readWindowPixels(WindowBuffer buffer, int w, int h, std::string* err) {
  std::vector<uint8_t> bottom_up(size_t(w) * size_t(h) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(buffer == WindowBuffer::Front ? GL_FRONT : GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  glReadBuffer(GL_BACK);
  if (GLenum e = glGetError(); e != GL_NO_ERROR) {
    *err = "GL error " + std::to_string(e) + " while reading the window";
    return {};
  }
  std::vector<uint8_t> px(bottom_up.size());
  const size_t row = size_t(w) * 4;
  for (int y = 0; y < h; ++y)
    std::memcpy(px.data() + size_t(y) * row, bottom_up.data() + size_t(h - 1 - y) * row, row);
  return px;
}

void clearToGrey(unsigned fbo, float grey) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glClearColor(grey, grey, grey, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void bindWindowFramebuffer() { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

void blitToWindow(unsigned fbo, int w, int h) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

bool StillPicture::upload(const uint8_t* top_row_first, int w, int h, std::string* err) {
  // Textures are bottom row first.
  std::vector<uint8_t> bottom_up;
  if (top_row_first) {
    bottom_up.resize(size_t(w) * size_t(h) * 4);
    const size_t row = size_t(w) * 4;
    for (int y = 0; y < h; ++y)
      std::memcpy(bottom_up.data() + size_t(y) * row, top_row_first + size_t(h - 1 - y) * row, row);
  }
  if (!tex_) {
    tex_ = gl::makeTexture();
    fbo_ = gl::makeFramebuffer();
  }
  glBindTexture(GL_TEXTURE_2D, tex_.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);  // RGBA rows are whole multiples of 4 bytes
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               top_row_first ? bottom_up.data() : nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex_.id(), 0);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    *err = "the full-quality frame's framebuffer is incomplete (status " + std::to_string(status) + ")";
    return false;
  }
  return true;
}

}  // namespace gp
