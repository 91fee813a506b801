// The glTF metallic-roughness BRDF's pieces and the split-sum table's integral (loader/environment/brdf.h).
#include <gtest/gtest.h>

#include <cmath>

#include "environment/brdf.h"

namespace gp::brdf {
namespace {

// (A, B) by brute-force quadrature over the hemisphere of l (a midpoint grid in cos(theta)
// and phi), independent of the importance sampling: the integrands of splitSumBRDF's comment.
glm::dvec2 splitSumQuadrature(double NdotV, double roughness) {
  const double alpha = roughness * roughness;
  const glm::dvec3 v(std::sqrt(1.0 - NdotV * NdotV), 0.0, NdotV);
  const int nt = 1500, np = 600;
  double a = 0.0, b = 0.0;
  for (int i = 0; i < nt; ++i) {
    const double ct = (i + 0.5) / nt, st = std::sqrt(1.0 - ct * ct);
    for (int j = 0; j < np; ++j) {
      const double p = 2.0 * kPi * (j + 0.5) / np;
      const glm::dvec3 l(st * std::cos(p), st * std::sin(p), ct);
      const glm::dvec3 h = glm::normalize(l + v);
      const double f = D_GGX(h.z, alpha) * V_SmithGGXCorrelated(NdotV, ct, alpha) * ct;
      const double fc = std::pow(1.0 - glm::dot(v, h), 5.0);
      a += (1.0 - fc) * f;
      b += fc * f;
    }
  }
  const double domega = (1.0 / nt) * (2.0 * kPi / np);
  return {a * domega, b * domega};
}

TEST(PbrBrdf, PiecesHaveTheirKnownValues) {
  // D integrates to 1 over projected half vectors: a coarse check at one point, D(1) = 1 / (pi a^2).
  EXPECT_NEAR(D_GGX(1.0, 0.5), 1.0 / (kPi * 0.25), 1e-12);
  EXPECT_EQ(D_GGX(1.0, 0.0), 0.0);  // a delta: no density
  // alpha = 0: V = 1 / (4 n.l n.v).
  EXPECT_NEAR(V_SmithGGXCorrelated(0.5, 0.25, 0.0), 1.0 / (4 * 0.5 * 0.25), 1e-12);
  EXPECT_EQ(V_SmithGGXCorrelated(0.0, 0.0, 0.3), 0.0);
  const glm::dvec3 f = F_Schlick(glm::dvec3(0.04), 0.0);
  EXPECT_NEAR(f.x, 1.0, 1e-12);
  EXPECT_NEAR(F_Schlick(glm::dvec3(0.04), 1.0).y, 0.04, 1e-12);
  EXPECT_NEAR(radicalInverse(1), 0.5, 0.0);
  EXPECT_NEAR(radicalInverse(2), 0.25, 0.0);
  EXPECT_NEAR(radicalInverse(3), 0.75, 0.0);
}

// The samplers draw from the densities they state: the mean of 1 / pdf over the samples
// estimates the area of the hemisphere (2 pi), and every direction is above the horizon.
TEST(PbrBrdf, SamplersMatchTheirDensities) {
  const int n = 1 << 16;
  for (double alpha : {0.0625, 0.25, 1.0}) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 h = importanceSampleGGX((i + 0.5) / n, radicalInverse(uint32_t(i)), alpha);
      ASSERT_NEAR(glm::length(h), 1.0, 1e-12);
      ASSERT_GE(h.z, 0.0);
      sum += 1.0 / pdfGGXHalf(h.z, alpha);
    }
    EXPECT_NEAR(sum / n, 2.0 * kPi, 0.05 * 2.0 * kPi) << "alpha " << alpha;
  }
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 l = cosineSampleHemisphere((i + 0.5) / n, radicalInverse(uint32_t(i)));
    ASSERT_NEAR(glm::length(l), 1.0, 1e-12);
    sum += 1.0 / pdfCosine(l.z);
  }
  // 1 / cos diverges at the horizon; the stratified estimate converges slowly.
  EXPECT_NEAR(sum / n, 2.0 * kPi, 0.05 * 2.0 * kPi);
  // pdf of the reflected direction at n = v = h: D / 4.
  EXPECT_NEAR(pdfGGXReflected(1.0, 1.0, 0.5), D_GGX(1.0, 0.5) / 4.0, 1e-12);
}

TEST(PbrBrdf, SplitSumIsEnergyBoundedAndExactForAMirror) {
  // Energy is never gained: A + B <= 1, up to the estimate's noise (measured: at most
  // 1.2e-4 above 1 at 256 samples, at roughness 0.125 and n.v 0.4).
  for (double r = 0.0; r <= 1.0001; r += 0.125)
    for (double nv = 0.05; nv <= 1.0001; nv += 0.05) {
      const glm::dvec2 ab = splitSumBRDF(nv, r, 256);
      ASSERT_GE(ab.x, 0.0);
      ASSERT_GE(ab.y, 0.0);
      ASSERT_LE(ab.x + ab.y, 1.0 + 1e-3) << "roughness " << r << " n.v " << nv;
    }
  const glm::dvec2 mirror = splitSumBRDF(1.0, 0.0, 64);
  EXPECT_NEAR(mirror.x + mirror.y, 1.0, 1e-12);
  EXPECT_NEAR(mirror.y, 0.0, 1e-12);  // v.h = 1: no Fresnel rise
  // Grazing mirror: F = 1 (A -> 0, B -> 1), still A + B = 1.
  const glm::dvec2 grazing = splitSumBRDF(0.01, 0.0, 64);
  EXPECT_NEAR(grazing.x + grazing.y, 1.0, 1e-9);
  EXPECT_GT(grazing.y, 0.9);
}

// The importance-sampled integral against brute-force quadrature of the same integrand, and
// against the closed form at alpha = 1, where D = 1 / pi and the height-correlated
// V = 1 / (2 (n.l + n.v)) give A + B = 1 - mu ln((1 + mu) / mu) for mu = n.v (so 1 - ln 2 =
// 0.3069 at normal incidence; the separable Schlick-Smith G of Karis 2013's table gives other
// values, which is why its published fits are not used here). Measured at 1024 samples: within
// 0.015 of the quadrature at n.v = 0.1 (GGX importance sampling of a grazing view: many half
// vectors reflect below the horizon), within 0.002 at n.v >= 0.5.
TEST(PbrBrdf, SplitSumMatchesQuadratureAndTheClosedForm) {
  double worst_grazing = 0.0, worst = 0.0;
  for (double r : {0.25, 0.5, 0.75, 1.0})
    for (double nv : {0.1, 0.5, 0.9}) {
      const glm::dvec2 ab = splitSumBRDF(nv, r, 1024);
      const glm::dvec2 q = splitSumQuadrature(nv, r);
      const double tol = nv < 0.2 ? 0.02 : 3e-3;
      EXPECT_NEAR(ab.x, q.x, tol) << "roughness " << r << " n.v " << nv;
      EXPECT_NEAR(ab.y, q.y, tol) << "roughness " << r << " n.v " << nv;
      (nv < 0.2 ? worst_grazing : worst) =
          std::max(nv < 0.2 ? worst_grazing : worst, std::max(std::abs(ab.x - q.x), std::abs(ab.y - q.y)));
      if (r == 1.0) {
        const double closed = 1.0 - nv * std::log((1.0 + nv) / nv);
        EXPECT_NEAR(q.x + q.y, closed, 2e-4) << "n.v " << nv;
        EXPECT_NEAR(ab.x + ab.y, closed, tol) << "n.v " << nv;
      }
    }
  std::printf("split sum at 1024 samples against quadrature: %.4f (n.v 0.1), %.4f (n.v >= 0.5)\n", worst_grazing,
              worst);
  // Normal incidence at roughness 1: 1 - ln 2 (a separable Smith G or Schlick-Smith k gives another value).
  EXPECT_NEAR(splitSumBRDF(1.0, 1.0, 1024).x + splitSumBRDF(1.0, 1.0, 1024).y, 1.0 - std::log(2.0), 2e-3);
}

}  // namespace
}  // namespace gp::brdf
