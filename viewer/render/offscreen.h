// An offscreen framebuffer the renderer draws into: RGBA8 colour and 32-bit float depth,
// optionally multisampled (resolved into a single-sample framebuffer for readback).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gl/objects.h"

namespace gp {

class OffscreenTarget {
 public:
  // Needs a current context. samples <= 1: no multisampling. False + `err` on failure.
  bool create(int width, int height, int samples, std::string* err);
  unsigned drawFramebuffer() const { return samples_ > 1 ? ms_fbo_.id() : fbo_.id(); }
  // Resolves (when multisampled) and reads RGBA8 pixels, top row first.
  std::vector<uint8_t> readRgba();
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

}  // namespace gp

namespace gp {
// Averages factor x factor blocks of sRGB-encoded RGBA8 pixels in linear light.
std::vector<uint8_t> downsampleRgba(const std::vector<uint8_t>& pixels, int width, int height,
                                    int factor);
}  // namespace gp
