// The loader reads each sample with the expected counts and values.
#include <gtest/gtest.h>

#include <cmath>

#include "loader.h"

namespace gp {
namespace {

Scene load(const std::string& rel, LoadOptions o = {}) {
  Scene s;
  LoadError e;
  EXPECT_TRUE(loadScene(std::string(GP_SOURCE_DIR) + "/" + rel, o, &s, &e)) << e.message;
  return s;
}

// The samples' sphere: 64 segments x 32 rings, seam and per-segment pole vertices.
void expectSampleSphere(const Scene& s) {
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.meshes[0].primitives.size(), 1u);
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), 31u * 65u + 2u * 64u);
  EXPECT_EQ(p.indices.size(), 3u * (2u * 64u + 2u * 64u * 30u));
  EXPECT_EQ(p.normals.size(), p.positions.size());
  EXPECT_EQ(p.texcoords0.size(), p.positions.size());
  EXPECT_FALSE(p.hasTangents());
  for (size_t i = 0; i < p.positions.size(); ++i) {
    ASSERT_NEAR(glm::length(p.positions[i]), 1.0f, 1e-5f);
    ASSERT_NEAR(glm::length(p.normals[i] - p.positions[i]), 0.0f, 1e-5f);
    // The samples' spherical mapping: v = acos(y) / pi (v = 0 at +Y).
    ASSERT_NEAR(p.texcoords0[i].y, std::acos(std::clamp(p.positions[i].y, -1.0f, 1.0f)) / float(M_PI), 1e-5f);
  }
  const BoundingSphere b = worldBoundingSphere(s);
  EXPECT_NEAR(glm::length(b.center), 0.0, 1e-6);
  EXPECT_NEAR(b.radius, 1.0, 1e-5);
}

TEST(Loader, WorksheetSample) {
  const Scene s = load("samples/worksheet/worksheet.gltf");
  expectSampleSphere(s);
  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[0];
  EXPECT_EQ(m.tangent_frame, TangentFrameRequest::Worksheet);
  EXPECT_FLOAT_EQ(m.metallic_factor, 1.0f);
  EXPECT_FLOAT_EQ(m.roughness_factor, 0.0f);
  EXPECT_FLOAT_EQ(m.normal_scale, 1.0f);
  ASSERT_TRUE(m.normal_texture.present());
  const Image& nm = s.images[size_t(m.normal_texture.image)];
  EXPECT_EQ(nm.width, 512);
  EXPECT_EQ(nm.height, 256);
  EXPECT_EQ(nm.channels, 3);
  EXPECT_FALSE(nm.srgb);  // normal maps are linear data
  // Camera: one perspective camera on node 1, 45 degrees, pose from the file.
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_NEAR(s.cameras[0].yfov, 0.7853981634, 1e-9);
  EXPECT_DOUBLE_EQ(s.cameras[0].znear, 0.1);
  EXPECT_DOUBLE_EQ(s.cameras[0].zfar, 100.0);
  ASSERT_EQ(s.camera_instances.size(), 1u);
  EXPECT_EQ(s.camera_instances[0].node, 1);
  EXPECT_NEAR(s.camera_instances[0].world[3].x, 1.2, 1e-12);
  EXPECT_NEAR(s.camera_instances[0].world[3].y, 0.8, 1e-12);
  EXPECT_NEAR(s.camera_instances[0].world[3].z, 3.0, 1e-12);
  // The camera looks at the origin: its -Z axis points from the eye to the centre.
  const glm::dvec3 forward = -glm::normalize(glm::dvec3(s.camera_instances[0].world[2]));
  EXPECT_NEAR(glm::length(forward + glm::normalize(glm::dvec3(1.2, 0.8, 3.0))), 0.0, 1e-6);
  // Environment: six 256x256 sRGB faces, identity rotation, intensity 1.
  ASSERT_EQ(s.env_kind, EnvKind::Cube);
  ASSERT_TRUE(s.environment.has_value());
  for (const Image& f : s.environment->faces) {
    EXPECT_EQ(f.width, 256);
    EXPECT_EQ(f.height, 256);
    EXPECT_TRUE(f.srgb);
    EXPECT_FALSE(f.isFloat());
  }
  EXPECT_FLOAT_EQ(s.environment->intensity, 1.0f);
  EXPECT_DOUBLE_EQ(s.environment->rotation.w, 1.0);
  EXPECT_EQ(s.decoded_images, 7);
  EXPECT_EQ(s.extensions_used, std::vector<std::string>{"EXT_lights_image_based"});
}

TEST(Loader, NissiBeachSample) {
  const Scene s = load("samples/nissibeach/nissibeach.gltf");
  expectSampleSphere(s);
  ASSERT_TRUE(s.environment.has_value());
  for (const Image& f : s.environment->faces) {
    EXPECT_EQ(f.width, 512);
    EXPECT_EQ(f.channels, 3);
  }
}

TEST(Loader, LeavesOutWhatThePartDoesNotRead) {
  LoadOptions o;
  o.decode_normal_maps = false;
  const Scene s = load("samples/worksheet/worksheet.gltf", o);
  EXPECT_EQ(s.decoded_images, 6);  // the six faces, not the normal map
  EXPECT_TRUE(s.images[size_t(s.materials[0].normal_texture.image)].pixels8.empty());
  o.env = "none";
  const Scene n = load("samples/worksheet/worksheet.gltf", o);
  EXPECT_EQ(n.decoded_images, 0);
  EXPECT_EQ(n.env_kind, EnvKind::None);
}

TEST(Loader, EnvFolderOverridesTheExtension) {
  LoadOptions o;
  o.env = std::string(GP_SOURCE_DIR) + "/samples/nissibeach";
  const Scene s = load("samples/worksheet/worksheet.gltf", o);
  ASSERT_TRUE(s.environment.has_value());
  EXPECT_EQ(s.environment->faces[0].width, 512);
  EXPECT_EQ(s.environment->source, o.env);
}

TEST(Loader, SceneWithoutEnvironmentUsesTheBuiltIn) {
  const Scene s = load("tests/data/builtin/sphere.gltf");
  EXPECT_EQ(s.env_kind, EnvKind::BuiltIn);
  EXPECT_FALSE(s.environment.has_value());
  EXPECT_EQ(s.decoded_images, 0);
}

}  // namespace
}  // namespace gp
