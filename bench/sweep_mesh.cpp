#include "sweep_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace gp::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::vec2 sphericalUv(const glm::dvec3& p) {
  return glm::vec2(float(0.5 + std::atan2(p.x, p.z) / (2.0 * kPi)),
                   float(std::acos(std::clamp(p.y, -1.0, 1.0)) / kPi));
}

// Winding by geometry rather than by bookkeeping: front faces point away from the centre.
void orientOutward(Primitive* prim) {
  for (size_t t = 0; t + 2 < prim->indices.size(); t += 3) {
    const glm::dvec3 a(prim->positions[prim->indices[t]]), b(prim->positions[prim->indices[t + 1]]),
        c(prim->positions[prim->indices[t + 2]]);
    if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0.0) std::swap(prim->indices[t + 1], prim->indices[t + 2]);
  }
}

}  // namespace

Primitive tetraSphere(int level) {
  std::vector<glm::dvec3> v = {{0.0, 0.0, 1.0},
                               {0.0, 0.942809, -0.333333},
                               {-0.816497, -0.471405, -0.333333},
                               {0.816497, -0.471405, -0.333333}};
  for (auto& p : v) p = glm::normalize(p);
  std::vector<glm::uvec3> tris = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      return mid[key] = uint32_t(v.size() - 1);
    };
    std::vector<glm::uvec3> next;
    next.reserve(tris.size() * 4);
    for (const auto& t : tris) {
      const uint32_t ab = midpoint(t.x, t.y);
      const uint32_t bc = midpoint(t.y, t.z);
      const uint32_t ca = midpoint(t.z, t.x);
      next.push_back({t.x, ab, ca});
      next.push_back({ab, t.y, bc});
      next.push_back({ca, bc, t.z});
      next.push_back({ab, bc, ca});
    }
    tris = std::move(next);
  }
  Primitive prim;
  prim.path = "tetra_sphere";
  for (const auto& p : v) {
    prim.positions.push_back(glm::vec3(p));
    prim.normals.push_back(glm::vec3(p));
    prim.texcoords0.push_back(sphericalUv(p));
  }
  // A triangle across the seam (u from ~1 to ~0) would interpolate through the whole map:
  // give its small-u corners copies with u + 1 (the sampler repeats).
  std::map<uint32_t, uint32_t> shifted;
  for (const auto& t : tris) {
    uint32_t idx[3] = {t.x, t.y, t.z};
    float umin = 2.0f, umax = -1.0f;
    for (uint32_t i : idx) umin = std::min(umin, prim.texcoords0[i].x), umax = std::max(umax, prim.texcoords0[i].x);
    if (umax - umin > 0.5f)
      for (uint32_t& i : idx)
        if (prim.texcoords0[i].x < 0.5f) {
          auto it = shifted.find(i);
          if (it == shifted.end()) {
            prim.positions.push_back(prim.positions[i]);
            prim.normals.push_back(prim.normals[i]);
            prim.texcoords0.push_back(prim.texcoords0[i] + glm::vec2(1.0f, 0.0f));
            it = shifted.emplace(i, uint32_t(prim.positions.size() - 1)).first;
          }
          i = it->second;
        }
    prim.indices.insert(prim.indices.end(), {idx[0], idx[1], idx[2]});
  }
  orientOutward(&prim);
  return prim;
}

Primitive uvSphere(int segments, int rings) {
  Primitive prim;
  prim.path = "uv_sphere";
  auto vertex = [&](double u, double v) {
    const double theta = kPi * v, phi = 2.0 * kPi * (u - 0.5);
    const glm::dvec3 p(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
    prim.positions.push_back(glm::vec3(p));
    prim.normals.push_back(glm::vec3(p));
    prim.texcoords0.push_back(glm::vec2(float(u), float(v)));
    return uint32_t(prim.positions.size() - 1);
  };
  std::vector<uint32_t> top, bottom;
  for (int j = 0; j < segments; ++j) top.push_back(vertex((j + 0.5) / segments, 0.0));
  std::vector<std::vector<uint32_t>> ring(size_t(rings + 1));
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j <= segments; ++j) ring[size_t(i)].push_back(vertex(double(j) / segments, double(i) / rings));
  for (int j = 0; j < segments; ++j) bottom.push_back(vertex((j + 0.5) / segments, 1.0));
  for (int j = 0; j < segments; ++j) {
    prim.indices.insert(prim.indices.end(), {top[size_t(j)], ring[1][size_t(j)], ring[1][size_t(j) + 1]});
    const auto& last = ring[size_t(rings - 1)];
    prim.indices.insert(prim.indices.end(), {bottom[size_t(j)], last[size_t(j) + 1], last[size_t(j)]});
  }
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const uint32_t a = ring[size_t(i)][size_t(j)], b = ring[size_t(i)][size_t(j) + 1];
      const uint32_t c = ring[size_t(i) + 1][size_t(j)], d = ring[size_t(i) + 1][size_t(j) + 1];
      prim.indices.insert(prim.indices.end(), {a, c, d, a, d, b});
    }
  orientOutward(&prim);
  return prim;
}

}  // namespace gp::bench
