#include "gltf/tangents.h"

#include <algorithm>
#include <cmath>

namespace gp {

namespace {

// The unit part of `d` orthogonal to unit `n`, or zero when (almost) nothing is left of it.
// Relative to |d|, so that a tiny mesh (|dP/du| ~ 1e-14) keeps its tangents.
glm::dvec3 perpendicularPart(glm::dvec3 d, glm::dvec3 n) {
  const double full = glm::length(d);
  d -= n * glm::dot(n, d);
  const double len = glm::length(d);
  return full > 0.0 && len > 1e-6 * full ? d / len : glm::dvec3(0.0);
}

// Any unit vector perpendicular to unit `n` (the fixed-sign branch of Duff et al. 2017).
glm::dvec3 anyPerpendicular(glm::dvec3 n) {
  const double s = n.z >= 0.0 ? 1.0 : -1.0;
  const double a = -1.0 / (s + n.z);
  return glm::dvec3(1.0 + s * n.x * n.x * a, s * n.x * n.y * a, -s * n.x);
}

double angleBetween(glm::dvec3 a, glm::dvec3 b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (la <= 0.0 || lb <= 0.0) return 0.0;
  return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
}

}  // namespace

std::vector<glm::vec4> generateUvTangents(const Primitive& prim) {
  if (!prim.hasTexcoords()) return {};
  const size_t count = prim.positions.size();
  std::vector<glm::dvec3> normal(count), sum_t(count, glm::dvec3(0.0)), sum_up(count, glm::dvec3(0.0));
  for (size_t i = 0; i < count; ++i) {
    const glm::dvec3 n(i < prim.normals.size() ? prim.normals[i] : glm::vec3(0.0f));
    const double len = glm::length(n);
    normal[i] = len > 0.0 ? n / len : glm::dvec3(0.0);
  }
  for (size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
    const uint32_t idx[3] = {prim.indices[t], prim.indices[t + 1], prim.indices[t + 2]};
    if (idx[0] >= count || idx[1] >= count || idx[2] >= count) continue;
    const glm::dvec3 p[3] = {glm::dvec3(prim.positions[idx[0]]), glm::dvec3(prim.positions[idx[1]]),
                             glm::dvec3(prim.positions[idx[2]])};
    const glm::dvec2 uv[3] = {glm::dvec2(prim.texcoords0[idx[0]]), glm::dvec2(prim.texcoords0[idx[1]]),
                              glm::dvec2(prim.texcoords0[idx[2]])};
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const glm::dvec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
    const double det = d1.x * d2.y - d2.x * d1.y;
    // Degenerate UVs (a zero-area or collinear UV triangle, e.g. a pole collapsed in v):
    // the derivatives do not exist; such a triangle votes for nothing.
    const double scale = std::abs(d1.x * d2.y) + std::abs(d2.x * d1.y);
    if (!(std::abs(det) > 1e-9 * scale) || scale == 0.0) continue;
    const glm::dvec3 dp_du = (e1 * d2.y - e2 * d1.y) / det;
    const glm::dvec3 dp_dv = (e2 * d1.x - e1 * d2.x) / det;
    for (int k = 0; k < 3; ++k) {
      const size_t v = idx[k];
      // Weighted by the corner angle, as MikkTSpace does, so that a vertex's tangent does not
      // depend on how its fan is split into triangles.
      const double w = angleBetween(p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
      const glm::dvec3 n = normal[v];
      if (n == glm::dvec3(0.0)) continue;
      sum_t[v] += w * perpendicularPart(dp_du, n);
      sum_up[v] += w * perpendicularPart(-dp_dv, n);
    }
  }
  std::vector<glm::vec4> out(count);
  for (size_t i = 0; i < count; ++i) {
    const glm::dvec3 n = normal[i];
    if (n == glm::dvec3(0.0)) {
      out[i] = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
      continue;
    }
    glm::dvec3 tg = perpendicularPart(sum_t[i], n);
    const glm::dvec3 up = perpendicularPart(sum_up[i], n);
    // Where the u direction cancels out or vanishes (a pole), the v direction still fixes
    // the frame: with bitangent = cross(n, t) image-up, t = cross(up, n).
    if (tg == glm::dvec3(0.0) && up != glm::dvec3(0.0)) tg = glm::normalize(glm::cross(up, n));
    if (tg == glm::dvec3(0.0)) tg = glm::normalize(anyPerpendicular(n));
    const double w = (up != glm::dvec3(0.0) && glm::dot(glm::cross(n, tg), up) < 0.0) ? -1.0 : 1.0;
    out[i] = glm::vec4(glm::vec3(tg), float(w));
  }
  return out;
}

std::vector<glm::vec4> generateUvTangents(const Primitive& prim, int texcoord) {
  if (texcoord == 0) return generateUvTangents(prim);  // empty without TEXCOORD_0
  Primitive from_set1;
  from_set1.positions = prim.positions;
  from_set1.normals = prim.normals;
  from_set1.texcoords0 = prim.texcoords1;
  from_set1.indices = prim.indices;
  return generateUvTangents(from_set1);
}

}  // namespace gp
