// The loader's side of --shading pbr (docs/pbr.md): the metallic-roughness model's material
// fields, COLOR_0, KHR_materials_emissive_strength, the images decoded only for a material the
// chosen shading shades with pbr, and the KHR_materials_* it does not model.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "loader.h"

namespace {

// 2 x 2 RGB PNG of (200, 100, 50).
const char* kPng =
    "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAIAAAD91JpzAAAAEElEQVR4nGM4kWIERAwQCgAorgV5QuEn7gAAAABJRU5ErkJggg==";
// One triangle: POSITION, NORMAL, TEXCOORD_0 (float), COLOR_0 (VEC3 normalized unsigned byte,
// 4-byte stride): red, (0, 0.2, 0), blue.
const char* kBuffer =
    "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/"
    "AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA//wAAAAAzAAAAAP8A";

// The PNG above cut inside its IDAT: its header probes, its decode fails.
const char* kCutPng = "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAIAAAD91JpzAAAAEElEQVR4nGM4";

// A glTF of one triangle whose material is `material` (JSON), with five textures 0..4 on images
// 0..4 (all the same PNG, or those of `cut` the cut one), and `extensions` as the file's
// extensionsUsed/Required members.
std::string gltf(const std::string& material, const std::string& extensions = "", const std::vector<int>& cut = {}) {
  std::string images, textures;
  for (int i = 0; i < 5; ++i) {
    const bool is_cut = std::find(cut.begin(), cut.end(), i) != cut.end();
    images += std::string(i ? "," : "") + "{\"uri\": \"" + (is_cut ? kCutPng : kPng) + "\"}";
    textures += std::string(i ? "," : "") + "{\"source\": " + std::to_string(i) + "}";
  }
  return std::string("{\"asset\": {\"version\": \"2.0\"},") + extensions +
         "\"scene\": 0, \"scenes\": [{\"nodes\": [0]}], \"nodes\": [{\"mesh\": 0}],"
         "\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0, \"NORMAL\": 1, \"TEXCOORD_0\": 2, "
         "\"COLOR_0\": 3}, \"material\": 0}]}],"
         "\"materials\": [" +
         material +
         "],"
         "\"textures\": [" +
         textures + "], \"images\": [" + images +
         "],"
         "\"buffers\": [{\"uri\": \"" +
         kBuffer +
         "\", \"byteLength\": 108}],"
         "\"bufferViews\": [{\"buffer\": 0, \"byteOffset\": 0, \"byteLength\": 36}, {\"buffer\": 0, \"byteOffset\": 36, "
         "\"byteLength\": 36}, {\"buffer\": 0, \"byteOffset\": 72, \"byteLength\": 24}, {\"buffer\": 0, \"byteOffset\": 96, "
         "\"byteLength\": 12, \"byteStride\": 4}],"
         "\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC3\", \"min\": [0, 0, 0], "
         "\"max\": [1, 1, 0]}, {\"bufferView\": 1, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC3\"}, "
         "{\"bufferView\": 2, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC2\"}, "
         "{\"bufferView\": 3, \"componentType\": 5121, \"normalized\": true, \"count\": 3, \"type\": \"VEC3\"}]}";
}

// Base colour 0, metallicRoughness 1, normal 2, occlusion 3, emissive 4.
const std::string kAllMaps =
    "{\"pbrMetallicRoughness\": {\"baseColorTexture\": {\"index\": 0}, \"metallicFactor\": 0.25, \"roughnessFactor\": "
    "0.75, \"metallicRoughnessTexture\": {\"index\": 1}}, \"normalTexture\": {\"index\": 2}, \"occlusionTexture\": "
    "{\"index\": 3, \"strength\": 0.5}, \"emissiveTexture\": {\"index\": 4, \"extensions\": {\"KHR_texture_transform\": "
    "{\"scale\": [2, 2]}}}, \"emissiveFactor\": [1, 0.5, 0.25], \"extensions\": {\"KHR_materials_emissive_strength\": "
    "{\"emissiveStrength\": 4}}}";

bool load(const std::string& text, const gp::LoadOptions& o, gp::Scene* scene, gp::LoadError* e) {
  return gp::loadSceneFromMemory("m.gltf", std::vector<unsigned char>(text.begin(), text.end()), {}, o, scene, e);
}

gp::LoadOptions shading(gp::Shading s, int part = 4) {
  gp::LoadOptions o;
  o.shading = s;
  o.part = part;
  return o;
}

std::vector<bool> decoded(const gp::Scene& s) {
  std::vector<bool> d;
  for (const auto& img : s.images) d.push_back(!img.pixels8.empty() || !img.pixelsf.empty());
  return d;
}

TEST(PbrMaterialLoader, ReadsTheModelsFieldsAndColor0) {
  gp::Scene s;
  gp::LoadError e;
  ASSERT_TRUE(load(gltf(kAllMaps, "\"extensionsUsed\": [\"KHR_materials_emissive_strength\", \"KHR_texture_transform\"],"),
                   shading(gp::Shading::Pbr), &s, &e))
      << e.message;
  ASSERT_EQ(s.materials.size(), 1u);
  const gp::Material& m = s.materials[0];
  EXPECT_FLOAT_EQ(m.metallic_factor, 0.25f);
  EXPECT_FLOAT_EQ(m.roughness_factor, 0.75f);
  EXPECT_EQ(m.metallic_roughness_texture.image, 1);
  EXPECT_EQ(m.occlusion_texture.image, 3);
  EXPECT_FLOAT_EQ(m.occlusion_strength, 0.5f);
  EXPECT_EQ(m.emissive_texture.image, 4);
  EXPECT_TRUE(m.emissive_texture.has_uv_transform);
  EXPECT_FLOAT_EQ(m.emissive_texture.uv_transform[0][0], 2.0f);
  EXPECT_EQ(m.emissive_factor, glm::vec3(1.0f, 0.5f, 0.25f));
  EXPECT_FLOAT_EQ(m.emissive_strength, 4.0f);
  // sRGB: base colour and emission; linear: metallicRoughness, normal, occlusion.
  EXPECT_TRUE(s.images[0].srgb);
  EXPECT_FALSE(s.images[1].srgb);
  EXPECT_FALSE(s.images[3].srgb);
  EXPECT_TRUE(s.images[4].srgb);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  // COLOR_0 as a VEC3 of normalized unsigned bytes: [0, 1], alpha 1.
  const gp::Primitive& p = s.meshes.at(0).primitives.at(0);
  ASSERT_EQ(p.colors0.size(), 3u);
  EXPECT_EQ(p.colors0[0], glm::vec4(1, 0, 0, 1));
  EXPECT_NEAR(p.colors0[1].y, 0.2f, 1e-6f);
  EXPECT_EQ(p.colors0[2], glm::vec4(0, 0, 1, 1));
}

TEST(PbrMaterialLoader, DecodesOnlyWhatTheShadingReads) {
  struct Case {
    gp::Shading shading;
    int part;
    std::vector<bool> images;  // base, metallicRoughness, normal, occlusion, emissive
  } cases[] = {
      {gp::Shading::Worksheet, 4, {true, false, true, false, false}},  // the worksheet path: none of the pbr maps
      {gp::Shading::Pbr, 4, {true, true, true, true, true}},
      {gp::Shading::Auto, 4, {true, true, true, true, true}},  // a rough dielectric: pbr
      {gp::Shading::Pbr, 3, {true, true, false, true, true}},  // no normal map in Part 3
  };
  for (const Case& c : cases) {
    gp::LoadOptions o = shading(c.shading, c.part);
    o.decode_normal_maps = c.part >= 4;
    gp::Scene s;
    gp::LoadError e;
    ASSERT_TRUE(load(gltf(kAllMaps), o, &s, &e)) << e.message;
    EXPECT_EQ(decoded(s), c.images) << int(c.shading) << " part " << c.part;
  }
  // Auto on a perfect mirror (metallic 1, roughness 0, no metallicRoughness map): the worksheet
  // path, so its occlusion and emissive maps stay undecoded.
  const std::string mirror =
      "{\"pbrMetallicRoughness\": {\"metallicFactor\": 1, \"roughnessFactor\": 0}, \"occlusionTexture\": {\"index\": 3}, "
      "\"emissiveTexture\": {\"index\": 4}, \"emissiveFactor\": [1, 1, 1]}";
  gp::Scene s;
  gp::LoadError e;
  ASSERT_TRUE(load(gltf(mirror), shading(gp::Shading::Auto), &s, &e)) << e.message;
  EXPECT_EQ(decoded(s), std::vector<bool>({false, false, false, false, false}));
  // In pbr: an occlusion of strength 0 and an emissive map under a black factor change no
  // pixel and are not decoded either.
  const std::string idle =
      "{\"occlusionTexture\": {\"index\": 3, \"strength\": 0}, \"emissiveTexture\": {\"index\": 4}}";
  ASSERT_TRUE(load(gltf(idle), shading(gp::Shading::Pbr), &s, &e)) << e.message;
  EXPECT_EQ(decoded(s), std::vector<bool>({false, false, false, false, false}));
}

TEST(PbrMaterialLoader, UnmodelledMaterialExtensionsAreRefusedWhenRequired) {
  for (const char* ext : {"KHR_materials_clearcoat", "KHR_materials_transmission", "KHR_materials_sheen",
                          "KHR_materials_specular", "KHR_materials_ior", "KHR_materials_volume"}) {
    gp::Scene s;
    gp::LoadError e;
    const std::string x = std::string("\"extensionsUsed\": [\"") + ext + "\"], \"extensionsRequired\": [\"" + ext + "\"],";
    EXPECT_FALSE(load(gltf(kAllMaps, x), shading(gp::Shading::Pbr), &s, &e));
    EXPECT_EQ(e.status, gp::LoadStatus::Unsupported) << ext;
    EXPECT_NE(e.message.find(std::string("required extension ") + ext + " is not supported (the material model"),
              std::string::npos)
        << e.message;
    // Only used: one warning, and the material renders as plain metallic-roughness.
    gp::Scene u;
    ASSERT_TRUE(load(gltf(kAllMaps, std::string("\"extensionsUsed\": [\"") + ext + "\"],"), shading(gp::Shading::Pbr), &u, &e))
        << e.message;
    ASSERT_EQ(u.warnings.size(), 1u) << ext;
    EXPECT_NE(u.warnings[0].find(std::string(ext) + " is not modelled"), std::string::npos) << u.warnings[0];
  }
  // emissive_strength and unlit are modelled: required, they load.
  gp::Scene s;
  gp::LoadError e;
  EXPECT_TRUE(load(gltf(kAllMaps,
                        "\"extensionsUsed\": [\"KHR_materials_emissive_strength\"], \"extensionsRequired\": "
                        "[\"KHR_materials_emissive_strength\"],"),
                   shading(gp::Shading::Pbr), &s, &e))
      << e.message;
}

TEST(PbrMaterialLoader, BadEmissiveValuesAreInputErrors) {
  for (const char* m : {"{\"emissiveFactor\": [1, -1, 0]}",
                        "{\"extensions\": {\"KHR_materials_emissive_strength\": {\"emissiveStrength\": -2}}}"}) {
    gp::Scene s;
    gp::LoadError e;
    EXPECT_FALSE(load(gltf(m), shading(gp::Shading::Pbr), &s, &e)) << m;
    EXPECT_EQ(e.status, gp::LoadStatus::Input) << m;
    EXPECT_NE(e.message.find("materials[0]"), std::string::npos) << e.message;
  }
}

}  // namespace

namespace {

// The images decode on several threads (loader/gltf/gltf_loader.cpp decodeAll); the failure is
// still the first image that fails in index order, every time, and the good images are the
// same as one by one.
TEST(PbrMaterialLoader, ParallelDecodeReportsTheFirstFailingImageInOrder) {
  for (int run = 0; run < 20; ++run) {
    gp::Scene scene;
    gp::LoadError e;
    ASSERT_FALSE(load(gltf(kAllMaps, "", {3, 1, 4}), shading(gp::Shading::Pbr), &scene, &e));
    EXPECT_EQ(e.message.rfind("m.gltf: images[1]: cannot decode the png image", 0), 0u) << e.message;
  }
  gp::Scene scene;
  gp::LoadError e;
  ASSERT_TRUE(load(gltf(kAllMaps), shading(gp::Shading::Pbr), &scene, &e)) << e.message;
  EXPECT_EQ(scene.decoded_images, 5);
  // (200, 100, 50) everywhere, of which the metallicRoughness map keeps green and blue and
  // the occlusion map red (channelsRead).
  const std::vector<std::vector<uint8_t>> texel = {{200, 100, 50}, {100, 50}, {200, 100, 50}, {200}, {200, 100, 50}};
  for (int i = 0; i < 5; ++i) {
    const gp::Image& img = scene.images[size_t(i)];
    const std::vector<uint8_t>& t = texel[size_t(i)];
    ASSERT_EQ(img.width, 2) << i;
    ASSERT_EQ(img.channels, int(t.size())) << i;
    ASSERT_EQ(img.pixels8.size(), 4 * t.size()) << i;
    for (size_t p = 0; p < 4; ++p)
      EXPECT_EQ(std::vector<uint8_t>(img.pixels8.begin() + long(p * t.size()), img.pixels8.begin() + long((p + 1) * t.size())), t)
          << i;
  }
}

}  // namespace
