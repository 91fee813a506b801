#include "levels.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
      // Every texture a material may read, pbr's among them (an image the chosen shading
      // leaves unread is not decoded at all, so bounding it too changes nothing there).
      for (const TextureRef* ref : {&mat.base_color_texture, &mat.normal_texture, &mat.metallic_roughness_texture,
                                    &mat.occlusion_texture, &mat.emissive_texture}) {
        if (!ref->present() || size_t(ref->image) >= n) continue;
        const std::vector<glm::vec2>& uv = ref->texcoord == 1 ? prim.texcoords1 : prim.texcoords0;
        if (uv.size() != prim.positions.size()) continue;  // that set is absent: never sampled
        const size_t img = size_t(ref->image);
        read[img] = true;
        const auto [w, h] = scene.image_sizes[img];
        if (ref->sampler.min_filter == kGlNearest || ref->sampler.min_filter == kGlLinear || w <= 0 || h <= 0) {
          rho2[img] = -1.0;
          continue;
        }
        const glm::dmat3 t(ref->uv_transform);
        const double uv_scale = std::abs(t[0][0] * t[1][1] - t[0][1] * t[1][0]) * double(w) * double(h);
        for (size_t v = 0; v < views.size() && rho2[img] >= 0.0; ++v) {
          const glm::dmat4 to_view = views[v].view * inst.world;
          const ViewScale& s = scales[v];
          for (size_t k = 0; k + 2 < prim.indices.size(); k += 3) {
            const uint32_t i0 = prim.indices[k], i1 = prim.indices[k + 1], i2 = prim.indices[k + 2];
            if (i0 >= prim.positions.size() || i1 >= prim.positions.size() || i2 >= prim.positions.size()) continue;
            const glm::dvec3 p0 = glm::dvec3(inst.world * glm::dvec4(glm::dvec3(prim.positions[i0]), 1.0));
            const glm::dvec3 p1 = glm::dvec3(inst.world * glm::dvec4(glm::dvec3(prim.positions[i1]), 1.0));
            const glm::dvec3 p2 = glm::dvec3(inst.world * glm::dvec4(glm::dvec3(prim.positions[i2]), 1.0));
            const double area = 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
            const glm::dvec2 a = uv[i0], b = uv[i1], c = uv[i2];
            const double texels = 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)) * uv_scale;
            if (!(area > 0.0) || !(texels > 0.0)) {
              // Degenerate in space: never covers a sample; in UV: every sample reads one
              // texel at the finest level, so nothing may be left out.
              if (area > 0.0) {
                rho2[img] = -1.0;
                break;
              }
              continue;
            }
            double r2;
            if (s.perspective) {
              // View space looks down -Z: depth is -z.
              double depth = std::numeric_limits<double>::infinity();
              for (uint32_t i : {i0, i1, i2})
                depth = std::min(depth, -(to_view * glm::dvec4(glm::dvec3(prim.positions[i]), 1.0)).z);
              if (!(depth > 0.0)) {
                rho2[img] = -1.0;
                break;
              }
              r2 = texels / area * depth * depth * s.cos_corner / (s.fx * s.fy);
            } else {
              r2 = texels / area / (s.fx * s.fy);
            }
            rho2[img] = std::min(rho2[img], r2);
          }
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
