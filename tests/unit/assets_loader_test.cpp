// Real assets (issue 9), loader side: extensions refused or ignored by name, quantized
// attributes, primitive modes, flat normals, sparse accessors, skins and morphs, scene
// choice, material and sampler fields, the scaled-camera warning. Files: tests/data/assets/
// (written by make_assets.py there).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "loader.h"

namespace gp {
namespace {

std::string asset(const std::string& name) { return std::string(GP_SOURCE_DIR) + "/tests/data/assets/" + name; }

Scene load(const std::string& name, int scene_index = -1) {
  Scene s;
  LoadError e;
  LoadOptions o;
  o.scene = scene_index;
  EXPECT_TRUE(loadScene(asset(name), o, &s, &e)) << e.message;
  return s;
}

int countWarnings(const Scene& s, const std::string& needle) {
  return int(std::count_if(s.warnings.begin(), s.warnings.end(),
                           [&](const std::string& w) { return w.find(needle) != std::string::npos; }));
}

// Triangles as sets of corner positions, so that two windings-equivalent expansions compare
// equal whatever their vertex order or start corner.
std::multiset<std::array<float, 9>> triangles(const Primitive& p) {
  std::multiset<std::array<float, 9>> out;
  for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    std::array<glm::vec3, 3> c = {p.positions[p.indices[t]], p.positions[p.indices[t + 1]],
                                  p.positions[p.indices[t + 2]]};
    // Rotate (keeping the winding) so the lexicographically smallest corner is first.
    auto less = [](const glm::vec3& a, const glm::vec3& b) {
      return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
    };
    while (less(c[1], c[0]) || less(c[2], c[0])) std::rotate(c.begin(), c.begin() + 1, c.end());
    out.insert({c[0].x, c[0].y, c[0].z, c[1].x, c[1].y, c[1].z, c[2].x, c[2].y, c[2].z});
  }
  return out;
}

TEST(AssetsExtensions, RequiredUnknownExtensionIsRefusedByName) {
  Scene s;
  LoadError e;
  EXPECT_FALSE(loadScene(asset("required_unknown.gltf"), LoadOptions(), &s, &e));
  EXPECT_EQ(e.status, LoadStatus::Unsupported);
  EXPECT_NE(e.message.find("EXT_mesh_gpu_instancing"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("extensionsRequired"), std::string::npos) << e.message;
}

TEST(AssetsExtensions, UsedUnknownExtensionsWarnOnceEach) {
  const Scene s = load("used_unknown.gltf");
  // Listed twice in extensionsUsed, and present on a material: still one warning.
  EXPECT_EQ(countWarnings(s, "KHR_materials_clearcoat"), 1);
  EXPECT_EQ(countWarnings(s, "KHR_materials_sheen"), 1);
  EXPECT_EQ(s.meshes.size(), 1u);
}

TEST(AssetsExtensions, ImplementedExtensionsMayBeRequired) {
  for (const char* f : {"quantized.gltf", "texture_transform.gltf", "unlit.gltf"}) {
    const Scene s = load(f);
    EXPECT_EQ(countWarnings(s, "is not implemented"), 0) << f;
    EXPECT_FALSE(s.extensions_required.empty()) << f;
  }
}

TEST(AssetsQuantization, IntegerPositionsNormalizedNormalsAndTexcoords) {
  const Scene s = load("quantized.gltf");
  ASSERT_EQ(s.meshes.size(), 1u);
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.positions.size(), 4u);
  // SHORT, not normalized: the integers themselves; the node's scale 0.01 brings them to metres.
  EXPECT_EQ(p.positions[1], glm::vec3(100, -100, 0));
  EXPECT_EQ(p.positions[3], glm::vec3(-100, 100, 0));
  for (const auto& n : p.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));  // BYTE 127 normalized
  EXPECT_NEAR(p.texcoords0[1].x, 1.0f, 1e-6f);  // USHORT 65535 normalized
  EXPECT_NEAR(p.texcoords0[1].y, 1.0f, 1e-6f);
  const BoundingSphere b = worldBoundingSphere(s);
  EXPECT_NEAR(b.radius, std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(glm::length(b.center), 0.0, 1e-9);
}

TEST(AssetsGeometry, MissingNormalGivesFlatNormals) {
  const Scene s = load("quad_modes.gltf");
  const Primitive& p = s.meshes[0].primitives[0];
  // Unwelded: one vertex per triangle corner, each with its face's normal.
  EXPECT_EQ(p.positions.size(), 6u);
  ASSERT_EQ(p.normals.size(), 6u);
  for (const auto& n : p.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
}

TEST(AssetsGeometry, TrianglesStripAndFanGiveTheSameTriangles) {
  const auto reference = triangles(load("quad_modes.gltf", 0).meshes[0].primitives[0]);
  EXPECT_EQ(reference.size(), 2u);
  for (int scene : {1, 2}) {
    const Scene s = load("quad_modes.gltf", scene);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].primitives[0].path, "meshes[" + std::to_string(scene) + "].primitives[0]");
    EXPECT_EQ(triangles(s.meshes[0].primitives[0]), reference) << "scene " << scene;
  }
}

TEST(AssetsGeometry, PointsAndLinesAreSkippedWithAWarning) {
  const Scene s = load("points_lines.gltf");
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.meshes[0].primitives.size(), 1u);
  EXPECT_EQ(s.meshes[0].primitives[0].path, "meshes[0].primitives[0]");
  EXPECT_EQ(countWarnings(s, "meshes[0].primitives[1].mode"), 1);
  EXPECT_EQ(countWarnings(s, "meshes[0].primitives[2].mode"), 1);
}

TEST(AssetsGeometry, SparseAccessorsAreApplied) {
  const Scene s = load("sparse.gltf");
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.positions.size(), 4u);
  EXPECT_EQ(p.positions[1], glm::vec3(1, -1, 0));
  EXPECT_EQ(p.positions[2], glm::vec3(2, 2, 0));  // substituted
  // NORMAL has no bufferView: zeros, then every element substituted.
  for (const auto& n : p.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
}

TEST(AssetsGeometry, SkinsAndMorphTargetsShowTheBindPose) {
  const Scene s = load("skin_morph.gltf");
  EXPECT_EQ(countWarnings(s, "bind pose"), 1);
  const Primitive& p = s.meshes[0].primitives[0];
  // The morph target (+5 in z at weight 1) and the rotated joint are not applied.
  for (const auto& v : p.positions) EXPECT_EQ(v.z, 0.0f);
  EXPECT_NEAR(worldBoundingSphere(s).radius, std::sqrt(2.0), 1e-6);
}

TEST(AssetsScenes, NoScenesRendersTheRootNodes) {
  const Scene s = load("no_scenes.gltf");
  EXPECT_EQ(s.scene_index, -1);
  ASSERT_EQ(s.instances.size(), 2u);
  EXPECT_EQ(s.instances[0].world[3].x, -2.0);
  EXPECT_EQ(s.instances[1].world[3].x, 2.0);
  EXPECT_EQ(countWarnings(s, "no scenes"), 1);
  Scene bad;
  LoadError e;
  LoadOptions o;
  o.scene = 1;
  EXPECT_FALSE(loadScene(asset("no_scenes.gltf"), o, &bad, &e));
  EXPECT_EQ(e.status, LoadStatus::Input);
}

TEST(AssetsScenes, SceneOptionPicksTheScene) {
  for (int i = 0; i < 3; ++i) {
    const Scene s = load("quad_modes.gltf", i);
    EXPECT_EQ(s.scene_index, i);
    ASSERT_EQ(s.instances.size(), 1u);
    EXPECT_EQ(s.instances[0].node, i);
  }
  Scene bad;
  LoadError e;
  LoadOptions o;
  o.scene = 3;
  EXPECT_FALSE(loadScene(asset("quad_modes.gltf"), o, &bad, &e));
  EXPECT_NE(e.message.find("scene 3 does not exist"), std::string::npos) << e.message;
}

glm::vec2 apply(const glm::mat3& m, glm::vec2 uv) { return glm::vec2(m * glm::vec3(uv, 1.0f)); }

TEST(AssetsMaterials, TextureTransformBecomesOneMatrix) {
  const Scene s = load("texture_transform.gltf", 0);
  ASSERT_EQ(s.materials.size(), 2u);
  const TextureRef& r = s.materials[0].base_color_texture;
  ASSERT_TRUE(r.has_uv_transform);
  // offset (0, 1), rotation pi/2: uv' = (v, 1 - u) (three.js / Babylon.js direction).
  for (glm::vec2 uv : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0.25f, 0.75f)}) {
    const glm::vec2 t = apply(r.uv_transform, uv);
    EXPECT_NEAR(t.x, uv.y, 1e-6f);
    EXPECT_NEAR(t.y, 1.0f - uv.x, 1e-6f);
  }
  const TextureRef& sc = s.materials[1].base_color_texture;
  ASSERT_TRUE(sc.has_uv_transform);
  EXPECT_EQ(apply(sc.uv_transform, glm::vec2(0.25f, 0.5f)), glm::vec2(0.5f, 1.0f));
  EXPECT_TRUE(s.materials[0].unlit);
}

TEST(AssetsMaterials, SecondTexcoordSetByTexCoordOrTransformOverride) {
  const Scene s = load("texcoord1.gltf", 0);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].base_color_texture.texcoord, 1);
  EXPECT_EQ(s.materials[1].base_color_texture.texcoord, 1);  // KHR_texture_transform texCoord
  const Primitive& p = s.meshes[0].primitives[0];
  // No NORMAL: flat normals unweld the vertices, and TEXCOORD_1 follows them.
  ASSERT_EQ(p.texcoords1.size(), p.positions.size());
  ASSERT_EQ(p.texcoords0.size(), p.positions.size());
  EXPECT_TRUE(p.hasTexcoordSet(1));
  for (size_t i = 0; i < p.positions.size(); ++i) {
    EXPECT_EQ(p.texcoords0[i], glm::vec2(0.25f, 0.25f));
    // The quad's UV: u = (x + 1) / 2, v = (1 - y) / 2 (top-left is (0, 0)).
    EXPECT_EQ(p.texcoords1[i], glm::vec2((p.positions[i].x + 1) / 2, (1 - p.positions[i].y) / 2));
  }
  // Decoded for base colour although set 0 is not its set.
  EXPECT_EQ(s.images[0].width, 2);
}

TEST(AssetsMaterials, DoubleSidedAlphaModesAndUnlit) {
  const Scene d = load("double_sided.gltf");
  EXPECT_FALSE(d.materials[0].double_sided);
  EXPECT_TRUE(d.materials[1].double_sided);
  const Scene a = load("alpha.gltf");
  EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::Mask);
  EXPECT_FLOAT_EQ(a.materials[0].alpha_cutoff, 0.5f);
  EXPECT_EQ(a.materials[1].alpha_mode, AlphaMode::Blend);
  EXPECT_TRUE(a.materials[1].unlit);
  const Scene u = load("unlit.gltf");
  EXPECT_TRUE(u.materials[0].unlit);
  EXPECT_EQ(u.materials[0].alpha_mode, AlphaMode::Opaque);
}

TEST(AssetsMaterials, SamplerFieldsReachTheTextureRef) {
  const Scene s = load("samplers.gltf");
  const Sampler& m = s.materials[0].base_color_texture.sampler;
  EXPECT_EQ(m.wrap_s, 0x8370);  // MIRRORED_REPEAT
  EXPECT_EQ(m.wrap_t, 0x812F);  // CLAMP_TO_EDGE
  EXPECT_EQ(m.min_filter, 0x2700);  // NEAREST_MIPMAP_NEAREST
  EXPECT_EQ(m.mag_filter, 0x2600);  // NEAREST
  const Sampler& p = s.materials[1].base_color_texture.sampler;
  EXPECT_EQ(p.min_filter, 0x2601);
  EXPECT_EQ(p.wrap_s, 0x2901);
}

TEST(AssetsCameras, ScaledCameraNodeWarns) {
  const Scene s = load("scaled_camera.gltf");
  ASSERT_EQ(s.camera_instances.size(), 1u);
  EXPECT_EQ(countWarnings(s, "nodes[1]: the camera node's world transform has scale or shear"), 1);
  // The pose keeps the scale: the view is its inverse as is (conventions.md).
  EXPECT_DOUBLE_EQ(s.camera_instances[0].world[0][0], 2.0);
  // A rotated, translated camera node is rigid: no warning.
  EXPECT_EQ(countWarnings(load("ortho_camera.gltf"), "scale or shear"), 0);
}

}  // namespace
}  // namespace gp
