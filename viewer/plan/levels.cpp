#include "levels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace gp {
namespace {

constexpr int kGlNearest = 0x2600, kGlLinear = 0x2601;

// What one view magnifies: perspective or not, focal lengths (or samples per world unit)
// in samples, and cos of the widest corner angle.
struct ViewScale {
  bool perspective = true;
  double fx = 0, fy = 0, cos_corner = 1;
};

ViewScale scaleOf(const LevelView& v) {
  ViewScale s;
  s.perspective = v.proj[2][3] != 0.0;
  s.fx = std::abs(v.proj[0][0]) * v.width / 2.0;
  s.fy = std::abs(v.proj[1][1]) * v.height / 2.0;
  if (s.perspective) {
    const double tx = 1.0 / std::abs(v.proj[0][0]), ty = 1.0 / std::abs(v.proj[1][1]);
    s.cos_corner = 1.0 / std::sqrt(1.0 + tx * tx + ty * ty);
  }
  return s;
}

// Per view, the smallest (UV area / world area) x depth^2 (orthographic: UV area / world
// area) over the triangles of one primitive instance and one texture coordinate set, the
// part of rho^2 that every image read through that set shares: an image's rho^2 is this
// times its texel count per unit UV area and the view's cos(a) / (fx fy). `level0`: the
// bound does not hold (a triangle of some area with none in UV, or at or behind the eye).
struct UvSetBound {
  bool level0 = false;
  std::vector<double> min_q;
};

// `world`: the primitive's positions in world space.
UvSetBound boundOf(const Primitive& prim, const std::vector<glm::dvec3>& world, const std::vector<glm::vec2>& uv,
                   const std::vector<LevelView>& views, const std::vector<ViewScale>& scales) {
  UvSetBound b;
  b.min_q.assign(views.size(), std::numeric_limits<double>::infinity());
  const size_t count = world.size();
  std::vector<double> depth(count);
  for (size_t v = 0; v < views.size() && !b.level0; ++v) {
    const bool perspective = scales[v].perspective;
    // View space looks down -Z: depth is -z.
    if (perspective)
      for (size_t i = 0; i < count; ++i) depth[i] = -(views[v].view * glm::dvec4(world[i], 1.0)).z;
    double& q = b.min_q[v];
    for (size_t k = 0; k + 2 < prim.indices.size(); k += 3) {
      const uint32_t i0 = prim.indices[k], i1 = prim.indices[k + 1], i2 = prim.indices[k + 2];
      if (i0 >= count || i1 >= count || i2 >= count) continue;
      const glm::dvec3 p0 = world[i0], p1 = world[i1], p2 = world[i2];
      const double area = 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
      if (!(area > 0.0)) continue;  // degenerate in space: never covers a sample
      const glm::dvec2 a = uv[i0], c1 = uv[i1], c2 = uv[i2];
      const double uv_area = 0.5 * std::abs((c1.x - a.x) * (c2.y - a.y) - (c2.x - a.x) * (c1.y - a.y));
      // Degenerate in UV: every sample reads one texel at the finest level, so nothing may
      // be left out.
      if (!(uv_area > 0.0)) {
        b.level0 = true;
        break;
      }
      double t = uv_area / area;
      if (perspective) {
        const double d = std::min({depth[i0], depth[i1], depth[i2]});
        if (!(d > 0.0)) {
          b.level0 = true;
          break;
        }
        t *= d * d;
      }
      q = std::min(q, t);
    }
  }
  return b;
}

}  // namespace

std::vector<int> finestUsefulLevels(const Scene& scene, const std::vector<LevelView>& views) {
  const size_t n = scene.image_sizes.size();
  // The smallest rho^2 per image over everything that samples it; < 0: read at level 0.
  std::vector<double> rho2(n, std::numeric_limits<double>::infinity());
  std::vector<bool> read(n, false);
  std::vector<ViewScale> scales;
  for (const LevelView& v : views) scales.push_back(scaleOf(v));
  for (const MeshInstance& inst : scene.instances) {
    if (inst.mesh < 0 || size_t(inst.mesh) >= scene.meshes.size()) continue;
    for (const Primitive& prim : scene.meshes[size_t(inst.mesh)].primitives) {
      if (prim.material < 0 || size_t(prim.material) >= scene.materials.size()) continue;
      const Material& mat = scene.materials[size_t(prim.material)];
      // The triangles' part of the bound, once per texture coordinate set that some
      // mipmapped image is read through (the pass over the triangles is the cost).
      std::optional<UvSetBound> bound[2];
      std::vector<glm::dvec3> world;  // its positions in world space, made for the first bound
      // Every texture a material may read, pbr's among them (an image the chosen shading
      // leaves unread is not decoded at all, so bounding it too changes nothing there).
      for (const TextureRef* ref : {&mat.base_color_texture, &mat.normal_texture, &mat.metallic_roughness_texture,
                                    &mat.occlusion_texture, &mat.emissive_texture}) {
        if (!ref->present() || size_t(ref->image) >= n) continue;
        const int set = ref->texcoord == 1 ? 1 : 0;
        const std::vector<glm::vec2>& uv = set == 1 ? prim.texcoords1 : prim.texcoords0;
        if (uv.size() != prim.positions.size()) continue;  // that set is absent: never sampled
        const size_t img = size_t(ref->image);
        read[img] = true;
        const auto [w, h] = scene.image_sizes[img];
        if (ref->sampler.min_filter == kGlNearest || ref->sampler.min_filter == kGlLinear || w <= 0 || h <= 0) {
          rho2[img] = -1.0;
          continue;
        }
        if (rho2[img] < 0.0) continue;
        // Texels per unit UV area, KHR_texture_transform's scale included; none (a singular
        // transform) or overflow: level 0.
        const glm::dmat3 t(ref->uv_transform);
        const double uv_scale = std::abs(t[0][0] * t[1][1] - t[0][1] * t[1][0]) * double(w) * double(h);
        if (!(uv_scale > 0.0) || !std::isfinite(uv_scale)) {
          rho2[img] = -1.0;
          continue;
        }
        if (!bound[set]) {
          if (world.empty())
            for (const glm::vec3& p : prim.positions) world.push_back(glm::dvec3(inst.world * glm::dvec4(glm::dvec3(p), 1.0)));
          bound[set] = boundOf(prim, world, uv, views, scales);
        }
        if (bound[set]->level0) {
          rho2[img] = -1.0;
          continue;
        }
        for (size_t v = 0; v < views.size(); ++v) {
          const ViewScale& s = scales[v];
          const double r2 = bound[set]->min_q[v] * uv_scale * (s.perspective ? s.cos_corner : 1.0) / (s.fx * s.fy);
          rho2[img] = std::min(rho2[img], r2);
        }
      }
    }
  }
  std::vector<int> levels(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (!read[i] || !(rho2[i] > 0.0) || !std::isfinite(rho2[i])) continue;
    const double lambda = 0.5 * std::log2(rho2[i]);
    int k = int(std::floor(lambda)) - 1;
    const auto [w, h] = scene.image_sizes[i];
    int most = 0;
    while ((std::max(w, h) >> (most + 1)) >= 1) ++most;
    levels[i] = std::clamp(k, 0, most);
  }
  return levels;
}

}  // namespace gp
