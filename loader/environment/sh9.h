// Irradiance of a cube-map environment as nine spherical-harmonic coefficients (the
// definition of conventions.md: EXT_lights_image_based's irradianceCoefficients). No GL.
#pragma once

#include <array>

#include <glm/glm.hpp>

#include "scene.h"

namespace gp {

// E_00, E_1-1, E_10, E_11, E_2-2, E_2-1, E_20, E_21, E_22 (Ramamoorthi and Hanrahan 2001's
// real basis and order, no Condon-Shortley phase), RGB each.
using SH9 = std::array<glm::dvec3, 9>;

// The nine real basis functions at the unit direction d, in the order of SH9:
// 0.282095, 0.488603 (y, z, x), 1.092548 (xy, yz), 0.315392 (3 z^2 - 1), 1.092548 xz,
// 0.546274 (x^2 - y^2).
std::array<double, 9> shBasis(const glm::dvec3& d);

// The irradiance E(n) = integral of L(w) max(0, n.w) dw of the six faces (GL face slots
// +X..-Z, the order of specularImages), projected on the basis: E_lm = A_l L_lm with
// L_lm = sum over texels of L Y_lm(w) dOmega and A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4.
// - Directions are the cube's own frame: the OpenGL cube-map coordinate of each texel centre
//   (cubeFaceDirection), i.e. before the light's rotation and the lookup rule's x negation;
//   each texel is weighted by its exact solid angle.
// - Linear light: 8-bit faces are sRGB-decoded; float faces (RGBD and HDR, as the loader
//   decodes them into Image::pixelsf) are taken as they are. A one-channel face is grey;
//   a fourth channel of an 8-bit face is ignored.
// - The light's intensity is NOT applied: the caller scales the result (or E(n)) by it.
// Faces may be of any size (each is taken as its own grid); an empty face contributes 0.
SH9 projectIrradianceSH(const std::array<Image, 6>& faces);

// E(n) = sum E_lm Y_lm(n) for a direction in the cube's frame (normalised here). A zero or
// non-finite direction gives the l = 0 term alone (the mean irradiance over directions).
glm::dvec3 evalIrradianceSH(const SH9& sh, glm::dvec3 dir_cube_frame);

}  // namespace gp
