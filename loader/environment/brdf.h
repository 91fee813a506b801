// The glTF 2.0 metallic-roughness BRDF's pieces (the specification's Appendix B) and the
// sampling routines that integrate it, in double, with no GL. One definition for the CPU
// reference renderer (the full integral over the environment), the prefilter (GGX
// importance sampling) and the GL path's split-sum table (splitSumBRDF).
//
// Roughness is the material's perceptual roughness; alpha = roughness^2 everywhere.
// Directions of the sampling routines are in a tangent frame whose +Z is the normal.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace gp::brdf {

constexpr double kPi = 3.14159265358979323846;

// The Trowbridge-Reitz (GGX) normal distribution D(h) = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2).
// alpha = 0 is a delta distribution, which no density can express: it returns 0 there
// (callers treat a perfect mirror as the reflection direction itself).
inline double D_GGX(double NdotH, double alpha) {
  const double a2 = alpha * alpha;
  if (a2 <= 0.0) return 0.0;
  const double d = NdotH * NdotH * (a2 - 1.0) + 1.0;
  return a2 / (kPi * d * d);
}

// The height-correlated Smith visibility V = G / (4 |n.l| |n.v|) of Appendix B:
// 0.5 / (n.l sqrt((n.v)^2 (1 - a2) + a2) + n.v sqrt((n.l)^2 (1 - a2) + a2)).
// 0 where both cosines are 0 (no light reaches or leaves).
inline double V_SmithGGXCorrelated(double NdotV, double NdotL, double alpha) {
  const double a2 = alpha * alpha;
  const double gv = NdotL * std::sqrt(NdotV * NdotV * (1.0 - a2) + a2);
  const double gl = NdotV * std::sqrt(NdotL * NdotL * (1.0 - a2) + a2);
  const double denom = gv + gl;
  return denom > 0.0 ? 0.5 / denom : 0.0;
}

// Schlick's Fresnel: f0 + (1 - f0) (1 - |v.h|)^5.
inline glm::dvec3 F_Schlick(glm::dvec3 f0, double VdotH) {
  const double c = 1.0 - std::clamp(VdotH, 0.0, 1.0);
  const double c2 = c * c;
  return f0 + (glm::dvec3(1.0) - f0) * (c2 * c2 * c);
}

// The Van der Corput radical inverse in base 2 of b (bits mirrored about the binary point):
// the second coordinate of the Hammersley set, in [0, 1).
inline double radicalInverse(uint32_t b) {
  b = (b << 16u) | (b >> 16u);
  b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
  b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
  b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
  b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
  return double(b) * 2.3283064365386963e-10;
}

// A half vector h distributed with density D(h) (n.h) (u1 picks the polar angle, u2 the
// azimuth; both in [0, 1)). alpha = 0 always gives +Z.
inline glm::dvec3 importanceSampleGGX(double u1, double u2, double alpha) {
  const double a2 = alpha * alpha;
  const double phi = 2.0 * kPi * u2;
  const double cos_t = std::sqrt(std::max(0.0, (1.0 - u1) / (1.0 + (a2 - 1.0) * u1)));
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  return {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
}

// The density (per solid angle) of importanceSampleGGX's half vector: D(h) (n.h).
inline double pdfGGXHalf(double NdotH, double alpha) { return D_GGX(NdotH, alpha) * NdotH; }

// The density (per solid angle) of the light direction l = reflect(-v, h) for such an h:
// D(h) (n.h) / (4 v.h). 0 where v.h <= 0.
inline double pdfGGXReflected(double NdotH, double VdotH, double alpha) {
  return VdotH > 0.0 ? pdfGGXHalf(NdotH, alpha) / (4.0 * VdotH) : 0.0;
}

// Smith's masking G1 of GGX for one direction: 2 n.v / (n.v + sqrt(alpha^2 + (1 - alpha^2) (n.v)^2)).
inline double G1_SmithGGX(double NdotV, double alpha) {
  const double a2 = alpha * alpha;
  const double denom = NdotV + std::sqrt(a2 + (1.0 - a2) * NdotV * NdotV);
  return denom > 0.0 ? 2.0 * NdotV / denom : 0.0;
}

// A half vector distributed as the normals visible from v (v in the +Z tangent frame,
// v.z > 0): density G1(v) max(0, v.h) D(h) / (n.v) (Heitz 2018, "Sampling the GGX
// Distribution of Visible Normals"). The reflected direction's weight f (n.l) / pdf is then
// F G2 / G1 <= F: far less variance than importanceSampleGGX for a Monte Carlo integral.
inline glm::dvec3 sampleGGXVisibleNormal(const glm::dvec3& v, double u1, double u2, double alpha) {
  const glm::dvec3 vh = glm::normalize(glm::dvec3(alpha * v.x, alpha * v.y, v.z));
  const double lensq = vh.x * vh.x + vh.y * vh.y;
  const glm::dvec3 t1 = lensq > 0.0 ? glm::dvec3(-vh.y, vh.x, 0.0) / std::sqrt(lensq) : glm::dvec3(1.0, 0.0, 0.0);
  const glm::dvec3 t2 = glm::cross(vh, t1);
  const double r = std::sqrt(std::clamp(u1, 0.0, 1.0)), phi = 2.0 * kPi * u2;
  const double p1 = r * std::cos(phi), s = 0.5 * (1.0 + vh.z);
  const double p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * r * std::sin(phi);
  const glm::dvec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
  const glm::dvec3 ne(alpha * nh.x, alpha * nh.y, std::max(0.0, nh.z));
  const double len = glm::length(ne);
  return len > 0.0 ? ne / len : glm::dvec3(0.0, 0.0, 1.0);
}

// The density (per solid angle) of l = reflect(-v, h) for sampleGGXVisibleNormal's h:
// G1(v) D(h) / (4 n.v).
inline double pdfGGXVisibleReflected(double NdotV, double NdotH, double alpha) {
  return NdotV > 0.0 ? G1_SmithGGX(NdotV, alpha) * D_GGX(NdotH, alpha) / (4.0 * NdotV) : 0.0;
}

// A direction distributed with density cos(theta) / pi over the +Z hemisphere (Malley).
inline glm::dvec3 cosineSampleHemisphere(double u1, double u2) {
  const double r = std::sqrt(std::clamp(u1, 0.0, 1.0));
  const double phi = 2.0 * kPi * u2;
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - u1))};
}

// The density of cosineSampleHemisphere's direction: max(0, n.l) / pi.
inline double pdfCosine(double NdotL) { return std::max(0.0, NdotL) / kPi; }

// The split-sum BRDF integral (Karis 2013) with the height-correlated visibility above:
// for a view at cos(theta_v) = NdotV, the specular directional albedo is F0 * A + B, with
//   A = integral of (1 - Fc) f_spec(F = 1) n.l dl,  B = integral of Fc f_spec(F = 1) n.l dl,
// Fc = (1 - v.h)^5, f_spec = D V (Appendix B). `samples` GGX half vectors of a Hammersley set
// ((i + 0.5) / samples, radicalInverse(i)); each contributes V (n.l) 4 (v.h) / (n.h).
// NdotV is clamped to [1e-4, 1] (the table's grazing edge); samples < 1 is taken as 1.
inline glm::dvec2 splitSumBRDF(double NdotV, double roughness, int samples) {
  NdotV = std::clamp(NdotV, 1e-4, 1.0);
  samples = std::max(samples, 1);
  const double alpha = roughness * roughness;
  const glm::dvec3 v(std::sqrt(1.0 - NdotV * NdotV), 0.0, NdotV);
  double a = 0.0, b = 0.0;
  for (int i = 0; i < samples; ++i) {
    const glm::dvec3 h = importanceSampleGGX((i + 0.5) / samples, radicalInverse(uint32_t(i)), alpha);
    const double VdotH = glm::dot(v, h);
    const glm::dvec3 l = 2.0 * VdotH * h - v;
    const double NdotL = l.z, NdotH = h.z;
    if (NdotL <= 0.0 || VdotH <= 0.0 || NdotH <= 0.0) continue;
    const double g_vis = V_SmithGGXCorrelated(NdotV, NdotL, alpha) * NdotL * 4.0 * VdotH / NdotH;
    const double c = 1.0 - VdotH, fc = c * c * c * c * c;
    a += (1.0 - fc) * g_vis;
    b += fc * g_vis;
  }
  return {a / samples, b / samples};
}

}  // namespace gp::brdf
