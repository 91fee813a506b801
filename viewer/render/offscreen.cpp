#include "offscreen.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>

#include "gl/gl.h"
#include "image/srgb.h"
#include "renderer.h"

namespace gp {

namespace {
// The RGBA colour of `fbo` as `type` (GL_UNSIGNED_BYTE or GL_FLOAT, T to match), as OpenGL
// reads it: bottom row first.
template <typename T>
std::vector<T> readBottomUp(GLuint fbo, int w, int h, GLenum type) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);  // RGBA rows are whole multiples of 4 bytes
  std::vector<T> px(size_t(w) * size_t(h) * 4);
  glReadPixels(0, 0, w, h, GL_RGBA, type, px.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  return px;
}

// Turns h rows of w RGBA texels over in place: bottom row first becomes top row first (images
// are written top row first), and back.
template <typename T>
void turnOver(std::vector<T>* px, int w, int h) {
  const size_t row = size_t(w) * 4;
  std::vector<T> tmp(row);
  for (size_t y = 0, z = size_t(h) - 1; h > 1 && y < z; ++y, --z) {
    std::copy_n(px->data() + y * row, row, tmp.data());
    std::copy_n(px->data() + z * row, row, px->data() + y * row);
    std::copy_n(tmp.data(), row, px->data() + z * row);
  }
}

bool attach(gl::Framebuffer* fbo, gl::Renderbuffer* color, gl::Renderbuffer* depth, int w, int h,
            int samples, std::string* err, GLenum color_format = GL_RGBA8) {
  *fbo = gl::makeFramebuffer();
  *color = gl::makeRenderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, color->id());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, color_format, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo->id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color->id());
  if (depth) {
    *depth = gl::makeRenderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, depth->id());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth->id());
  }
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    *err = "offscreen framebuffer incomplete (status " + std::to_string(status) + ")";
    return false;
  }
  return true;
}
}  // namespace

bool OffscreenTarget::create(int width, int height, int samples, std::string* err) {
  width_ = width;
  height_ = height;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size) {
    *err = "output size " + std::to_string(width) + "x" + std::to_string(height) +
           " is beyond this context's limit of " + std::to_string(max_size);
    return false;
  }
  if (!attach(&fbo_, &color_, samples > 1 ? nullptr : &depth_, width, height, 0, err)) return false;
  samples_ = 1;
  if (samples > 1) {
    if (!attach(&ms_fbo_, &ms_color_, &ms_depth_, width, height, samples, err)) return false;
    GLint got = 0;
    glBindRenderbuffer(GL_RENDERBUFFER, ms_color_.id());
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
    samples_ = got;
  }
  return true;
}

bool OffscreenTarget::createAudit(int width, int height, std::string* err) {
  width_ = width;
  height_ = height;
  samples_ = 1;
  return attach(&fbo_, &color_, &depth_, width, height, 0, err, GL_RGBA32F);
}

std::vector<float> OffscreenTarget::readRgbaFloat() {
  std::vector<float> px = readBottomUp<float>(fbo_.id(), width_, height_, GL_FLOAT);
  turnOver(&px, width_, height_);
  return px;
}

std::vector<uint8_t> OffscreenTarget::readRgbaBottomUp() {
  if (samples_ > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  std::vector<uint8_t> out = readBottomUp<uint8_t>(fbo_.id(), width_, height_, GL_UNSIGNED_BYTE);
  // Over the transparent clear (0, 0, 0, 0) the framebuffer holds colour times alpha (BLEND
  // surfaces, multisample resolve); images are straight alpha. Alpha 0 and 255 are unchanged.
  for (size_t i = 0; i < out.size(); i += 4) {
    const unsigned a = out[i + 3];
    if (a == 0 || a == 255) continue;
    for (size_t c = 0; c < 3; ++c) out[i + c] = uint8_t(std::min(255u, (out[i + c] * 255u + a / 2) / a));
  }
  return out;
}

std::vector<uint8_t> OffscreenTarget::readRgba() {
  std::vector<uint8_t> px = readRgbaBottomUp();
  turnOver(&px, width_, height_);
  return px;
}

bool SupersampledTarget::create(int width, int height, int ssaa, int msaa, std::string* err) {
  width_ = width;
  height_ = height;
  ssaa_ = std::max(ssaa, 1);
  msaa_ = std::max(msaa, 0);
  return target_.create(width * ssaa_, height * ssaa_, msaa_, err);
}

void SupersampledTarget::draw(Renderer& renderer, const CameraPose& pose) {
  const int w = target_.width(), h = target_.height();
  // M_tex and the projection follow the camera and the viewport actually drawn.
  const CameraMatrices cam = cameraMatrices(pose, w, h, renderer.reversedZ());
  renderer.draw(cam, target_.drawFramebuffer(), w, h);
}

std::vector<uint8_t> SupersampledTarget::read() {
  if (ssaa_ <= 1) return target_.readRgba();
  return downsampleRgba(target_.readRgbaBottomUp(), target_.width(), target_.height(), ssaa_, RowOrder::BottomUp);
}

std::vector<uint8_t> downsampleRgba(const std::vector<uint8_t>& px, int width, int height, int f, RowOrder order) {
  if (f <= 1 && order == RowOrder::TopFirst) return px;
  if (f <= 1) {  // the rows turned over, nothing averaged
    std::vector<uint8_t> out = px;
    turnOver(&out, width, height);
    return out;
  }
  // Tables of each byte's linear value and of alpha / 255, so that no sample divides.
  static const std::array<float, 256> lut = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[size_t(i)] = srgbToLinear(float(i) / 255.0f);
    return t;
  }();
  static const std::array<float, 256> alpha = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[size_t(i)] = float(i) / 255.0f;
    return t;
  }();
  const ThresholdEncoder& encode = srgbResolveEncoder();  // lround(linearToSrgb(l) * 255), by table
  const int w = width / f, h = height / f;
  std::vector<uint8_t> out(size_t(w) * size_t(h) * 4);
  const float inv = 1.0f / float(f * f);
  const size_t stride = size_t(width) * 4;
  // Output rows [y0, y1), top row first; source row r of a bottom-up buffer is height-1-r.
  auto rows = [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      uint8_t* o = &out[size_t(y) * size_t(w) * 4];
      for (int x = 0; x < w; ++x, o += 4) {
        float sum[4] = {0, 0, 0, 0};
        for (int sy = 0; sy < f; ++sy) {
          const int r = y * f + sy;
          const uint8_t* p = px.data() + size_t(order == RowOrder::BottomUp ? height - 1 - r : r) * stride + size_t(x * f) * 4;
          for (int sx = 0; sx < f; ++sx, p += 4) {
            // Straight alpha: average colour weighted by alpha, so transparent pixels add none.
            const float a = alpha[p[3]];
            sum[0] += lut[p[0]] * a;
            sum[1] += lut[p[1]] * a;
            sum[2] += lut[p[2]] * a;
            sum[3] += a;
          }
        }
        for (int c = 0; c < 3; ++c) o[c] = encode(sum[3] > 0.0f ? std::clamp(sum[c] / sum[3], 0.0f, 1.0f) : 0.0f);
        // lround of a non-negative value, without the library call: up from the integer part
        // when the rest is a half or more (x - trunc(x) is exact in float).
        const float av = std::clamp(sum[3] * inv, 0.0f, 1.0f) * 255.0f;
        const int ai = int(av);
        o[3] = uint8_t(ai + (av - float(ai) >= 0.5f ? 1 : 0));
      }
    }
  };
  // Halves of the picture on two threads where it is worth a thread (a 512 x 512 picture at
  // --ssaa 2: 7 -> 4 ms here); each output pixel is computed as on one.
  const bool split = size_t(w) * size_t(h) * size_t(f) * size_t(f) >= (size_t(1) << 18) &&
                     std::thread::hardware_concurrency() > 1 && h > 1;
  if (!split) {
    rows(0, h);
    return out;
  }
  std::thread other(rows, h / 2, h);
  rows(0, h / 2);
  other.join();
  return out;
}

}  // namespace gp
