// The channels the loader leaves out of a texture (loader/scene.h Image::first_channel): an
// occlusion map keeps red, a metallicRoughness map green and blue, an image both use keeps
// all three, and the renderer puts the kept channels back where the shader reads them, so
// the picture is the one the full image gives. A grey metallicRoughness or occlusion image
// reads as grey in every channel, as glTF viewers expand it. An ORM texture (one image for
// both maps, read the same way) is read once: the variant has no occlusion sampler and the
// picture is that of the same texels in two images.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "gl_support.h"
#include "loader.h"
#include "plan/camera.h"
#include "plan/environment_prep.h"

namespace gp {
namespace {

// 2 x 2 PNGs: RGB texels (10, 200, 30) (90, 60, 250) (250, 128, 0) (0, 255, 255), and a grey
// one (40, 220, 128, 255).
const char* kRgbPng =
    "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAIAAAD91JpzAAAAFklEQVR42mPgOiEXZfOL4VcDA8P//wAkAwX541JVWAAAAABJRU5ErkJggg==";
const char* kGreyPng =
    "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAAAAABX3VL4AAAADklEQVR42mPQuMPQ8B8ABj0ChMiBiN4AAAAASUVORK5CYII=";

// A quad facing +Z with texture coordinates 0..1, its material the first of `materials`
// (glTF objects, comma-separated), texture k the image k of `images` (data URIs).
std::string quadOf(const std::string& materials, const std::vector<std::string>& images) {
  // POSITION (4 x VEC3), NORMAL (4 x VEC3), TEXCOORD_0 (4 x VEC2), indices (6 x u16).
  const char* buffer =
      "data:application/octet-stream;base64,"
      "AACAvwAAgL8AAAAAAACAPwAAgL8AAAAAAACAPwAAgD8AAAAAAACAvwAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/"
      "AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAgD8AAIA/AACAPwAAgD8AAAAAAAAAAAAAAAAAAAEAAgAAAAIAAwA=";
  std::string textures, uris;
  for (size_t k = 0; k < images.size(); ++k) {
    textures += (k ? ", " : "") + std::string("{\"source\": ") + std::to_string(k) + "}";
    uris += (k ? ", " : "") + std::string("{\"uri\": \"") + images[k] + "\"}";
  }
  return std::string(
             "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0]}],"
             "\"nodes\": [{\"mesh\": 0}], \"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0,"
             "\"NORMAL\": 1, \"TEXCOORD_0\": 2}, \"indices\": 3, \"material\": 0}]}],"
             "\"materials\": [") +
         materials + "], \"textures\": [" + textures + "], \"images\": [" + uris + "], \"buffers\": [{\"uri\": \"" + buffer +
         "\", \"byteLength\": 140}], \"bufferViews\": [{\"buffer\": 0, \"byteOffset\": 0, \"byteLength\": 48}, "
         "{\"buffer\": 0, \"byteOffset\": 48, \"byteLength\": 48}, {\"buffer\": 0, \"byteOffset\": 96, \"byteLength\": "
         "32}, {\"buffer\": 0, \"byteOffset\": 128, \"byteLength\": 12}], \"accessors\": [{\"bufferView\": 0, "
         "\"componentType\": 5126, \"count\": 4, \"type\": \"VEC3\", \"min\": [-1, -1, 0], \"max\": [1, 1, 0]}, "
         "{\"bufferView\": 1, \"componentType\": 5126, \"count\": 4, \"type\": \"VEC3\"}, {\"bufferView\": 2, "
         "\"componentType\": 5126, \"count\": 4, \"type\": \"VEC2\"}, {\"bufferView\": 3, \"componentType\": 5123, "
         "\"count\": 6, \"type\": \"SCALAR\"}]}";
}

// The quad with `material` and images 0 and 1 the PNGs given.
std::string quad(const std::string& material, const char* image0, const char* image1) {
  return quadOf(material, {image0, image1});
}

Scene load(const std::string& text) {
  Scene s;
  LoadError e;
  LoadOptions o;
  o.shading = Shading::Pbr;
  EXPECT_TRUE(loadSceneFromMemory("q.gltf", std::vector<unsigned char>(text.begin(), text.end()), {}, o, &s, &e))
      << e.message;
  return s;
}

// The image as the file has it in R, G and B again: the kept channels in place, the dropped
// ones (and a grey image's G and B) given `fill` or the grey value.
Image expanded(const Image& img, bool grey_everywhere, uint8_t fill) {
  Image out = img;
  out.channels = 3;
  out.first_channel = 0;
  const size_t n = size_t(img.width) * size_t(img.height);
  out.pixels8.assign(n * 3, fill);
  for (size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const int k = c - img.first_channel;
      if (k >= 0 && k < img.channels) out.pixels8[p * 3 + size_t(c)] = img.pixels8[p * size_t(img.channels) + size_t(k)];
      else if (grey_everywhere) out.pixels8[p * 3 + size_t(c)] = img.pixels8[p * size_t(img.channels)];
    }
  return out;
}

test::Pixels draw(Scene s) {
  RenderSettings rs;
  rs.shading = Shading::Pbr;
  PrepareInfo info;
  prepareEnvironment(&s, rs, PrepareOptions{}, &info);
  std::string err;
  test::Pixels px = test::render(s, rs, autoCamera(worldBoundingSphere(s), 1.0), 48, 48, &err);
  EXPECT_TRUE(err.empty()) << err;
  return px;
}

// The active uniforms of each variant the renderer compiles for `s` under `rs` that `pick` takes.
std::vector<std::vector<std::string>> uniformsOfCompiled(Scene s, const RenderSettings& rs,
                                                         const std::function<bool(const ShaderKey&)>& pick) {
  PrepareInfo info;
  prepareEnvironment(&s, rs, PrepareOptions{}, &info);
  Renderer r;
  std::string err;
  EXPECT_TRUE(r.init(&err) && r.setScene(s, rs, &err)) << err;
  std::vector<std::vector<std::string>> out;
  for (const ShaderKey& k : r.compiledKeys())
    if (pick(k)) out.push_back(r.activeUniforms(k));
  glFinish();  // llvmpipe done before the renderer goes
  return out;
}

const std::string kMrOcclusion =
    "{\"pbrMetallicRoughness\": {\"metallicRoughnessTexture\": {\"index\": 0}}, \"occlusionTexture\": {\"index\": 1}}";

TEST(TextureChannels, TheLoaderKeepsWhatTheMaterialReads) {
  // metallicRoughness on image 0, occlusion on image 1: green and blue, then red.
  Scene s = load(quad(kMrOcclusion, kRgbPng, kRgbPng));
  ASSERT_EQ(s.images.size(), 2u);
  EXPECT_EQ(s.images[0].channels, 2);
  EXPECT_EQ(s.images[0].first_channel, 1);
  EXPECT_EQ(s.images[0].pixels8, (std::vector<uint8_t>{200, 30, 60, 250, 128, 0, 255, 255}));
  EXPECT_EQ(s.images[1].channels, 1);
  EXPECT_EQ(s.images[1].first_channel, 0);
  EXPECT_EQ(s.images[1].pixels8, (std::vector<uint8_t>{10, 90, 250, 0}));
  // One image for both (occlusion, roughness, metal packed): all three stay.
  const std::string packed =
      "{\"pbrMetallicRoughness\": {\"metallicRoughnessTexture\": {\"index\": 0}}, \"occlusionTexture\": {\"index\": 0}}";
  s = load(quad(packed, kRgbPng, kRgbPng));
  EXPECT_EQ(s.images[0].channels, 3);
  EXPECT_EQ(s.images[0].first_channel, 0);
}

// The picture of the quad whose metallicRoughness and occlusion maps are `maps` (loaded with
// `channels` channels kept) equals that of the same scene with every image expanded
// (expanded()); returns it.
test::Pixels expectTheExpandedPicture(const char* maps, int channels, bool grey_everywhere,
                                      uint8_t fill) {
  const Scene reduced = load(quad(kMrOcclusion, maps, maps));
  EXPECT_EQ(reduced.images[0].channels, channels);
  Scene full = reduced;
  for (Image& img : full.images) img = expanded(img, grey_everywhere, fill);
  const test::Pixels a = draw(reduced), b = draw(full);
  EXPECT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(a.rgba, b.rgba);
  return a;
}

TEST(TextureChannels, KeptChannelsGiveTheFullImagesPicture) {
  ASSERT_TRUE(test::ensureContext());
  // The dropped channels filled with what the shader must not read.
  const test::Pixels a = expectTheExpandedPicture(kRgbPng, 2, false, 77);
  // And the picture depends on those texels (it is not flat).
  bool varies = false;
  for (size_t i = 4; i < a.rgba.size() && !varies; i += 4) varies = a.rgba[i] != a.rgba[0];
  EXPECT_TRUE(varies);
}

TEST(TextureChannels, GreyMapsReadAsGreyInEveryChannel) {
  ASSERT_TRUE(test::ensureContext());
  expectTheExpandedPicture(kGreyPng, 1, true, 0);
}

TEST(TextureChannels, AnOrmTextureIsReadOnce) {
  ASSERT_TRUE(test::ensureContext());
  const std::string orm =
      "{\"pbrMetallicRoughness\": {\"metallicRoughnessTexture\": {\"index\": 0}}, \"occlusionTexture\": {\"index\": 0}}";
  const Scene packed = load(quad(orm, kRgbPng, kRgbPng));
  const Scene apart = load(quad(kMrOcclusion, kRgbPng, kRgbPng));  // the same texels in two images
  RenderSettings rs;
  rs.shading = Shading::Pbr;
  auto keyOf = [&](const Scene& s) {
    return primitiveShaderKey(s.meshes[0].primitives[0], &s.materials[0], s.env_kind, rs, true);
  };
  const ShaderKey one = keyOf(packed), two = keyOf(apart);
  ASSERT_TRUE(one.occlusion_map && one.metallic_roughness_map);
  EXPECT_TRUE(one.occlusion_from_mr);
  EXPECT_NE(one.defines().find("#define OCCLUSION_FROM_MR"), std::string::npos);
  EXPECT_FALSE(two.occlusion_from_mr) << "two images are two reads";
  // A transform on one of the two reads, or another texture coordinate set, is two reads.
  Scene moved = packed;
  moved.materials[0].occlusion_texture.has_uv_transform = true;
  moved.materials[0].occlusion_texture.uv_transform[2][0] = 0.5f;
  EXPECT_FALSE(keyOf(moved).occlusion_from_mr);
  // The variant has no occlusion sampler, and the picture is the one of two reads.
  const auto compiled = uniformsOfCompiled(packed, rs, [](const ShaderKey& k) { return k.occlusion_from_mr; });
  EXPECT_FALSE(compiled.empty());
  for (const std::vector<std::string>& u : compiled) {
    EXPECT_EQ(std::find(u.begin(), u.end(), "u_occlusion_map"), u.end());
    EXPECT_NE(std::find(u.begin(), u.end(), "u_occlusion_strength"), u.end());
  }
  const test::Pixels a = draw(packed), b = draw(apart);
  EXPECT_EQ(a.rgba, b.rgba);
  // And occlusion matters in this picture: without it, another one.
  Scene none = packed;
  none.materials[0].occlusion_texture = TextureRef();
  EXPECT_NE(draw(none).rgba, a.rgba);
}

// The plan's packing (viewer/plan/plan.h): a material with five images of one size, read the
// same way, reads roughness from the normal map's alpha, metal from the emissive map's and
// the occlusion from the (opaque) base colour's; neither map has a texture of its own, and
// the picture is the one of the five read apart (images named twice are not packed).
TEST(TextureChannels, ScalarMapsRideInTheAlphaOfTheMapsBesideThem) {
  ASSERT_TRUE(test::ensureContext());
  const std::string five =
      "{\"pbrMetallicRoughness\": {\"baseColorTexture\": {\"index\": 0}, \"metallicRoughnessTexture\": {\"index\": 1}},"
      " \"normalTexture\": {\"index\": 2}, \"occlusionTexture\": {\"index\": 3}, \"emissiveTexture\": {\"index\": 4},"
      " \"emissiveFactor\": [0.5, 0.5, 0.5]}";
  std::vector<std::string> rgb5(5, kRgbPng);
  const Scene packed = load(quadOf(five, rgb5));
  // An unused second material names the metallicRoughness and occlusion images again.
  const Scene apart = load(quadOf(five + ", {\"pbrMetallicRoughness\": {\"metallicRoughnessTexture\": {\"index\": 1}},"
                                         " \"occlusionTexture\": {\"index\": 3}}",
                                  rgb5));
  RenderSettings rs;
  rs.shading = Shading::Pbr;
  const ScenePlan plan = planFor(packed, rs, true);
  const ShaderKey& k = plan.primitives.at(0).key;
  EXPECT_EQ(k.roughness_host, AlphaHost::Normal);
  EXPECT_EQ(k.metal_host, AlphaHost::Emissive);
  EXPECT_EQ(k.occlusion_host, AlphaHost::BaseColor);
  EXPECT_FALSE(k.metallic_roughness_map);
  EXPECT_TRUE(k.occlusion_map);
  EXPECT_NE(k.defines().find("#define ROUGHNESS_TEXEL normal_texel.a"), std::string::npos);
  EXPECT_EQ(plan.texture(1), nullptr);
  EXPECT_EQ(plan.texture(3), nullptr);
  ASSERT_TRUE(plan.texture(0) && plan.texture(2) && plan.texture(4));
  EXPECT_EQ(plan.texture(2)->alpha, (AlphaSource{1, 1}));
  EXPECT_EQ(plan.texture(4)->alpha, (AlphaSource{1, 2}));
  EXPECT_EQ(plan.texture(0)->alpha, (AlphaSource{3, 0}));
  EXPECT_EQ(plan.texture(2)->format, TextureFormat::RGBA8);
  EXPECT_EQ(plan.carriers(1), (std::vector<int>{2, 4}));
  const ScenePlan apart_plan = planFor(apart, rs, true);
  EXPECT_TRUE(apart_plan.primitives.at(0).key.metallic_roughness_map);
  EXPECT_EQ(apart_plan.primitives.at(0).key.occlusion_host, AlphaHost::Own);
  EXPECT_TRUE(apart_plan.texture(1) && apart_plan.texture(3));
  // The compiled variant samples neither map.
  const auto compiled = uniformsOfCompiled(packed, rs, [](const ShaderKey& c) { return c.pbr; });
  ASSERT_EQ(compiled.size(), 1u);
  const std::vector<std::string>& u = compiled[0];
  EXPECT_EQ(std::find(u.begin(), u.end(), "u_metallic_roughness_map"), u.end());
  EXPECT_EQ(std::find(u.begin(), u.end(), "u_occlusion_map"), u.end());
  EXPECT_NE(std::find(u.begin(), u.end(), "u_normal_map"), u.end());
  const test::Pixels a = draw(packed), b = draw(apart);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  int worst = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
  EXPECT_LE(worst, 1) << "the packed picture is not the one of five reads";
  // And the packed maps matter in it: without the occlusion, or roughness and metal, another.
  Scene no_occlusion = packed;
  no_occlusion.materials[0].occlusion_texture = TextureRef();
  EXPECT_NE(draw(no_occlusion).rgba, a.rgba);
  Scene no_mr = packed;
  no_mr.materials[0].metallic_roughness_texture = TextureRef();
  EXPECT_NE(draw(no_mr).rgba, a.rgba);
}

// What stops the packing: a blended base colour's alpha is read (the occlusion keeps its
// texture); another sampler on the metallicRoughness map, one image for two maps, or one
// image a JPEG and the other not, keeps roughness and metal in their own; without an
// emissive map, the base colour takes metal.
TEST(TextureChannels, PackingNeedsAFreeAlphaAndTheSameReads) {
  std::vector<std::string> rgb5(5, kRgbPng);
  auto material = [](const std::string& extra_mr, const std::string& tail) {
    return "{\"pbrMetallicRoughness\": {\"baseColorTexture\": {\"index\": 0}, \"metallicRoughnessTexture\": {\"index\": 1" +
           extra_mr + "}}, \"normalTexture\": {\"index\": 2}, \"occlusionTexture\": {\"index\": 3}" + tail + "}";
  };
  const std::string emissive = ", \"emissiveTexture\": {\"index\": 4}, \"emissiveFactor\": [1, 1, 1]";
  RenderSettings rs;
  rs.shading = Shading::Pbr;
  auto keyOf = [&](const Scene& s) { return planFor(s, rs, true).primitives.at(0).key; };
  ShaderKey k = keyOf(load(quadOf(material("", emissive + ", \"alphaMode\": \"BLEND\""), rgb5)));
  EXPECT_EQ(k.roughness_host, AlphaHost::Normal);
  EXPECT_EQ(k.metal_host, AlphaHost::Emissive);
  EXPECT_EQ(k.occlusion_host, AlphaHost::Own);
  Scene moved = load(quadOf(material("", emissive), rgb5));
  moved.materials[0].metallic_roughness_texture.sampler.wrap_s = 0x812F;  // CLAMP_TO_EDGE
  k = keyOf(moved);
  EXPECT_TRUE(k.metallic_roughness_map);
  EXPECT_EQ(k.roughness_host, AlphaHost::Own);
  EXPECT_EQ(k.occlusion_host, AlphaHost::Normal);
  Scene shared = load(quadOf(material("", emissive), rgb5));
  shared.materials[0].emissive_texture.image = 1;  // the metallicRoughness image, named twice
  k = keyOf(shared);
  EXPECT_TRUE(k.metallic_roughness_map);
  EXPECT_EQ(k.occlusion_host, AlphaHost::Normal);
  Scene jpeg = load(quadOf(material("", emissive), rgb5));
  jpeg.image_headers[1].idct_scaled = true;  // reduced as a JPEG is: its sides rounded up
  k = keyOf(jpeg);
  EXPECT_TRUE(k.metallic_roughness_map);
  EXPECT_EQ(k.occlusion_host, AlphaHost::Normal);
  k = keyOf(load(quadOf(material("", ""), rgb5)));
  EXPECT_EQ(k.roughness_host, AlphaHost::Normal);
  EXPECT_EQ(k.metal_host, AlphaHost::BaseColor);
  EXPECT_EQ(k.occlusion_host, AlphaHost::Own);
  // The worksheet path packs nothing.
  rs.shading = Shading::Worksheet;
  k = keyOf(load(quadOf(material("", emissive), rgb5)));
  EXPECT_EQ(k.roughness_host, AlphaHost::Own);
  EXPECT_EQ(k.occlusion_host, AlphaHost::Own);
}

}  // namespace
}  // namespace gp
