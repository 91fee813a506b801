// An offscreen framebuffer the renderer draws into: RGBA8 colour and 32-bit float depth,
// optionally multisampled (resolved into a single-sample framebuffer for readback).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gl/objects.h"

namespace gp {

class Renderer;
struct CameraPose;

class OffscreenTarget {
 public:
  // Needs a current context. samples <= 1: no multisampling. False + `err` on failure.
  bool create(int width, int height, int samples, std::string* err);
  unsigned drawFramebuffer() const { return samples_ > 1 ? ms_fbo_.id() : fbo_.id(); }
  // Resolves (when multisampled) and reads straight-alpha RGBA8 pixels, top row first.
  std::vector<uint8_t> readRgba();
  // The same pixels as OpenGL reads them, bottom row first (no copy to turn them over).
  std::vector<uint8_t> readRgbaBottomUp();
  // The numerics audit target (docs/numerics.md): RGBA32F colour, 32F depth, one sample.
  // Needs a current context. False + `err` on failure.
  bool createAudit(int width, int height, std::string* err);
  // Reads the audit target's RGBA32F pixels (NaN and Inf kept), top row first.
  std::vector<float> readRgbaFloat();
  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }  // samples actually allocated

 private:
  int width_ = 0, height_ = 0, samples_ = 0;
  gl::Framebuffer fbo_, ms_fbo_;
  gl::Renderbuffer color_, depth_, ms_color_, ms_depth_;
};

// The GL picture of `gltf-preview render` and of the window at rest: drawn at ssaa x ssaa
// times the picture's size (each sample multisampled `msaa` times), resolved, read back and
// averaged in linear light (downsampleRgba). One code path, so the two are byte-identical.
class SupersampledTarget {
 public:
  // Needs a current context. False + `err` on failure (e.g. beyond the renderbuffer limit).
  bool create(int width, int height, int ssaa, int msaa, std::string* err);
  // Draws the renderer's scene through `pose` at the supersampled size.
  void draw(Renderer& renderer, const CameraPose& pose);
  // The picture: straight-alpha RGBA8 at width x height, top row first.
  std::vector<uint8_t> read();
  int width() const { return width_; }
  int height() const { return height_; }
  int ssaa() const { return ssaa_; }
  int msaa() const { return msaa_; }

 private:
  OffscreenTarget target_;
  int width_ = 0, height_ = 0, ssaa_ = 1, msaa_ = 0;
};

}  // namespace gp

namespace gp {
enum class RowOrder { TopFirst,
                      BottomUp };
// Averages factor x factor blocks of sRGB-encoded RGBA8 pixels in linear light; the result
// is top row first, `order` says how the rows of `pixels` lie.
std::vector<uint8_t> downsampleRgba(const std::vector<uint8_t>& pixels, int width, int height,
                                    int factor, RowOrder order = RowOrder::TopFirst);
}  // namespace gp
