// The finest mip level a picture can read of each texture (docs/performance.md): from the
// views (output size times supersampling, and the cameras) and the scene's geometry, a
// conservative bound, so that the loader decodes (JPEG at 1/2, 1/4, 1/8 in libjpeg-turbo,
// other formats decoded, then halved) and the renderer uploads no level finer than that.
// No GL.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "scene.h"

namespace gp {

// One view the picture is drawn from: the camera's view and projection, and the size of
// the framebuffer in samples (the output size times --ssaa per axis).
struct LevelView {
  glm::dmat4 view{1.0};
  glm::dmat4 proj{1.0};
  int width = 0, height = 0;
};

// For each scene image (by index, scene.image_sizes giving its full size): how many times
// it may be halved before it is uploaded, 0 for images no view reads.
//
// The bound: a texture is sampled at level lambda = log2(rho), rho the larger length of the
// texel coordinate's derivatives along x and y in texels per sample; rho^2 >= |det J|, the
// texel area one sample covers. For a triangle of world area A, mapped onto T texels of
// the image (its UV area times the KHR_texture_transform scale times width x height),
// seen in perspective at a depth of at least z (its vertices' smallest view depth), one
// sample covers at least (T / A) z^2 cos(a) / (fx fy) texels, fx and fy the focal lengths
// in samples and a the largest angle of the view's corners off its axis (orthographic:
// (T / A) / (sx sy), s the samples per world unit). The smallest rho over every triangle of
// every instance that samples the image, in every view, gives lambda_min; the image is
// halved floor(lambda_min) - 1 times (one level of margin for the driver's approximations
// of rho), never below 1 x 1. Level 0 wherever the bound does not hold: a triangle at or
// behind the eye's plane, a sampler without mipmaps (min filter NEAREST or LINEAR), or a
// degenerate triangle.
std::vector<int> finestUsefulLevels(const Scene& scene, const std::vector<LevelView>& views);

}  // namespace gp
