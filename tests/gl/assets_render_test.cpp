// Real assets (issue 9), rendered: the three triangle modes and a quantized quad give one
// picture; KHR_texture_transform, TEXCOORD_1, samplers, doubleSided, alphaMode MASK and
// BLEND, KHR_materials_unlit and orthographic cameras, each checked on pixels whose
// expected values follow from the file (tests/data/assets/make_assets.py says how).
#include <gtest/gtest.h>

#include <cstdlib>
#include <initializer_list>
#include <set>

#include "gl/gl.h"
#include "gl_support.h"
#include "loader.h"
#include "render/offscreen.h"

namespace gp {
namespace {

constexpr int kSize = 64;

Scene load(const std::string& name, int scene_index = -1) {
  Scene s;
  LoadError e;
  LoadOptions o;
  o.scene = scene_index;
  EXPECT_TRUE(loadScene(std::string(GP_SOURCE_DIR) + "/tests/data/assets/" + name, o, &s, &e)) << e.message;
  return s;
}

// The scene's first camera node, else the auto camera.
CameraPose poseOf(const Scene& s) {
  if (!s.camera_instances.empty())
    return {s.cameras[size_t(s.camera_instances[0].camera)], s.camera_instances[0].world};
  return autoCamera(worldBoundingSphere(s), 1.0);
}

RenderSettings settings(int part, BackgroundMode bg = BackgroundMode::Env, glm::vec3 color = glm::vec3(0.0f)) {
  RenderSettings rs = test::worksheetSettings();
  rs.part = part;
  rs.background = {bg, color};
  return rs;
}

test::Pixels draw(const Scene& s, const RenderSettings& rs) {
  std::string err;
  test::Pixels px = test::render(s, rs, poseOf(s), kSize, kSize, &err);
  EXPECT_EQ(px.width, kSize) << err;
  return px;
}

// Pixel (x, y), top row first, is within `tol` of rgb (and of alpha a when a >= 0).
::testing::AssertionResult near(const test::Pixels& px, int x, int y, glm::ivec3 rgb, int tol = 1, int a = -1) {
  if (px.rgba.empty()) return ::testing::AssertionFailure() << "no pixels";
  const uint8_t* p = px.at(x, y);
  bool ok = std::abs(p[0] - rgb.x) <= tol && std::abs(p[1] - rgb.y) <= tol && std::abs(p[2] - rgb.z) <= tol;
  if (a >= 0) ok = ok && std::abs(p[3] - a) <= tol;
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "pixel (" << x << ", " << y << ") is (" << int(p[0]) << ", " << int(p[1])
                                       << ", " << int(p[2]) << ", " << int(p[3]) << "), expected (" << rgb.x << ", "
                                       << rgb.y << ", " << rgb.z << (a >= 0 ? ", " + std::to_string(a) : "") << ")";
}

// Each (x, y) has its colour within one level (near).
struct At {
  int x, y;
  glm::ivec3 rgb;
};
void expectColours(const test::Pixels& px, std::initializer_list<At> want, const std::string& what = "") {
  for (const At& a : want) EXPECT_TRUE(near(px, a.x, a.y, a.rgb)) << what;
}

int maxDifference(const test::Pixels& a, const test::Pixels& b) {
  int worst = 0;
  for (size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i) worst = std::max(worst, std::abs(a.rgba[i] - b.rgba[i]));
  return a.rgba.size() == b.rgba.size() ? worst : 256;
}

size_t coveredPixels(const test::Pixels& px) {
  size_t n = 0;
  for (size_t i = 3; i < px.rgba.size(); i += 4) n += px.rgba[i] > 0;
  return n;
}

TEST(AssetsRender, TriangleModesGiveOnePicture) {
  const test::Pixels list = draw(load("quad_modes.gltf", 0), settings(3, BackgroundMode::Transparent));
  EXPECT_GT(coveredPixels(list), size_t(kSize * kSize / 4));
  for (int scene : {1, 2})
    EXPECT_EQ(maxDifference(list, draw(load("quad_modes.gltf", scene), settings(3, BackgroundMode::Transparent))), 0)
        << "scene " << scene;
}

TEST(AssetsRender, QuantizedQuadScaledByItsNodeMatchesTheFloatQuad) {
  const test::Pixels f = draw(load("quad_modes.gltf", 0), settings(3));
  const test::Pixels q = draw(load("quantized.gltf"), settings(3));
  EXPECT_LE(maxDifference(f, q), 1);
}

TEST(AssetsRender, TextureTransformRotatesAndOffsets) {
  // uv' = (v, 1 - u): the quadrants turn a quarter (make_assets.py).
  const test::Pixels px = draw(load("texture_transform.gltf", 0), settings(3));
  expectColours(px, {{16, 16, {0, 0, 255}}, {48, 16, {255, 0, 0}}, {16, 48, {255, 255, 255}}, {48, 48, {0, 255, 0}}});
}

TEST(AssetsRender, TextureTransformScales) {
  // Scale 2 with clamping: the whole texture in the top-left quarter, its last texel beyond.
  const test::Pixels px = draw(load("texture_transform.gltf", 1), settings(3));
  expectColours(px, {{8, 8, {255, 0, 0}}, {24, 8, {0, 255, 0}}, {8, 24, {0, 0, 255}}, {24, 24, {255, 255, 255}}, {48, 48, {255, 255, 255}}});
}

TEST(AssetsRender, SecondTexcoordSet) {
  // TEXCOORD_0 would paint it all red; TEXCOORD_1 shows the quadrants as they are.
  for (int scene : {0, 1}) {
    const test::Pixels px = draw(load("texcoord1.gltf", scene), settings(4));
    expectColours(px, {{16, 16, {255, 0, 0}}, {48, 16, {0, 255, 0}}, {16, 48, {0, 0, 255}}, {48, 48, {255, 255, 255}}},
                  "scene " + std::to_string(scene));
  }
}

TEST(AssetsRender, MirroredRepeatAndRepeatSamplers) {
  // u runs 0..2 across the quad over a red | green texture; texel centres at x = 8, 24, 40, 56.
  const test::Pixels mirrored = draw(load("samplers.gltf", 0), settings(3));
  expectColours(mirrored, {{8, 32, {255, 0, 0}}, {24, 32, {0, 255, 0}}, {40, 32, {0, 255, 0}}, {56, 32, {255, 0, 0}}});
  const test::Pixels repeat = draw(load("samplers.gltf", 1), settings(3));
  // LINEAR magnification and pixel centres 1/32 texel off the texel centres: a few per cent of
  // the neighbour, large once sRGB-encoded; REPEAT still reads red where MIRRORED reads green.
  EXPECT_TRUE(near(repeat, 40, 32, {255, 0, 0}, 60));
  EXPECT_TRUE(near(repeat, 56, 32, {0, 255, 0}, 60));
}

TEST(AssetsRender, SamplerStateAndMipmapsOnTheTexture) {
  ASSERT_TRUE(test::ensureContext());
  const Scene s = load("samplers.gltf", 0);
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err) && r.setScene(s, settings(3), &err)) << err;
  const GLuint tex = r.textureId(s.materials[0].base_color_texture.image);
  ASSERT_NE(tex, 0u);
  glBindTexture(GL_TEXTURE_2D, tex);
  GLint v = 0;
  glGetTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, &v);
  EXPECT_EQ(v, GL_MIRRORED_REPEAT);
  glGetTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, &v);
  EXPECT_EQ(v, GL_CLAMP_TO_EDGE);
  glGetTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, &v);
  EXPECT_EQ(v, GL_NEAREST_MIPMAP_NEAREST);
  glGetTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, &v);
  EXPECT_EQ(v, GL_NEAREST);
  // A mipmapped filter: the 2x1 image has its 1x1 level.
  glGetTexLevelParameteriv(GL_TEXTURE_2D, 1, GL_TEXTURE_WIDTH, &v);
  EXPECT_EQ(v, 1);

  const Scene s1 = load("samplers.gltf", 1);
  Renderer r1;
  ASSERT_TRUE(r1.init(&err) && r1.setScene(s1, settings(3), &err)) << err;
  glBindTexture(GL_TEXTURE_2D, r1.textureId(s1.materials[1].base_color_texture.image));
  glGetTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, &v);
  EXPECT_EQ(v, GL_REPEAT);
  // LINEAR: no mipmaps are generated.
  glGetTexLevelParameteriv(GL_TEXTURE_2D, 1, GL_TEXTURE_WIDTH, &v);
  EXPECT_EQ(v, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
}

TEST(AssetsRender, DoubleSidedDrawsBackFacesWithTheNormalTowardTheEye) {
  // Part 1 shows the environment in the normal's direction: (0, 0.6, 0.8) is sky, the
  // unflipped (0, -0.6, -0.8) would be ground.
  // Over Part 1's default background, #000000 (an env background is drawn in Part 1 too).
  const test::Pixels back = draw(load("double_sided.gltf", 0), settings(1, BackgroundMode::Color));
  const test::Pixels front = draw(load("double_sided.gltf", 1), settings(1, BackgroundMode::Color));
  const int y = kSize / 2, left = kSize / 2 - 12, right = kSize / 2 + 12;
  EXPECT_TRUE(near(back, left, y, {0, 0, 0}, 0)) << "the single-sided back face is culled";
  const uint8_t* p = back.at(right, y);
  EXPECT_GT(int(p[2]), int(p[0])) << "sky, not ground";
  EXPECT_TRUE(near(back, right, y, {front.at(right, y)[0], front.at(right, y)[1], front.at(right, y)[2]}, 1));
}

TEST(AssetsRender, AlphaMaskDiscardsBelowTheCutoff) {
  const test::Pixels px = draw(load("alpha.gltf", 0), settings(3, BackgroundMode::Transparent));
  EXPECT_EQ(px.at(16, 32)[3], 0) << "alpha 0.2 < 0.5: discarded";
  EXPECT_TRUE(near(px, 48, 32, {255, 255, 255}, 0, 255)) << "alpha 0.9: kept, drawn opaque";
}

TEST(AssetsRender, AlphaBlendBackToFrontOverAColour) {
  // Far green at half alpha, then near red at half alpha, over black (in encoded values):
  // (0, 127.5, 0), then (127.5, 63.75, 0). The file lists the red quad first.
  const test::Pixels px = draw(load("alpha.gltf", 1), settings(3, BackgroundMode::Color));
  EXPECT_TRUE(near(px, 32, 32, {128, 64, 0}, 1, 255));
}

TEST(AssetsRender, AlphaBlendOverTransparentIsStraightAlpha) {
  // Coverage 0.5 + 0.5 * 0.5 = 0.75; straight colour (127.5, 63.75, 0) / 0.75 = (170, 85, 0).
  const test::Pixels px = draw(load("alpha.gltf", 1), settings(3, BackgroundMode::Transparent));
  EXPECT_TRUE(near(px, 32, 32, {170, 85, 0}, 2, 191));
}

TEST(AssetsRender, UnlitShowsTheBaseColourEncodedOnce) {
  // Linear (0.5, 0.25, 1.0) -> sRGB (188, 137, 255); no environment term.
  for (int part : {3, 4}) {
    const test::Pixels px = draw(load("unlit.gltf"), settings(part));
    EXPECT_TRUE(near(px, 32, 32, {188, 137, 255}, 1, 255)) << "part " << part;
  }
}

TEST(AssetsRender, OrthographicBackgroundIsTheForwardAxisEverywhere) {
  const Scene s = load("ortho_camera.gltf");
  ASSERT_EQ(s.camera_instances.size(), 1u);
  const test::Pixels px = draw(s, settings(2));
  // The four corners look along the same direction: one colour.
  const uint8_t* c0 = px.at(0, 0);
  for (auto [x, y] : {std::pair{kSize - 1, 0}, std::pair{0, kSize - 1}, std::pair{kSize - 1, kSize - 1}})
    EXPECT_TRUE(near(px, x, y, {c0[0], c0[1], c0[2]}, 0));
  // The mirror quad in the middle is drawn (the quad's normal differs from the forward axis).
  const uint8_t* m = px.at(kSize / 2, kSize / 2);
  EXPECT_FALSE(m[0] == c0[0] && m[1] == c0[1] && m[2] == c0[2]);
}

TEST(AssetsRender, OrthographicMirrorReflectsOneDirection) {
  // Parallel view rays off a flat mirror: one reflected direction, one colour over the quad
  // (an eye at a point would sweep the reflection across the ground's checker cells).
  const test::Pixels px = draw(load("ortho_camera.gltf"), settings(3));
  const uint8_t* c = px.at(kSize / 2, kSize / 2);
  for (auto [dx, dy] : {std::pair{-6, -4}, std::pair{6, -4}, std::pair{-6, 4}, std::pair{6, 4}})
    EXPECT_TRUE(near(px, kSize / 2 + dx, kSize / 2 + dy, {c[0], c[1], c[2]}, 0));
}

TEST(AssetsRender, MirroringNodeReversesTheWinding) {
  // Scale (-1, 1, 1): culled as a back face unless the front face follows the determinant.
  const test::Pixels px = draw(load("mirrored.gltf"), settings(3, BackgroundMode::Transparent));
  EXPECT_EQ(coveredPixels(px), size_t(kSize * kSize));
}

// The material variants of this issue compile and link: each flag alone, and all of them
// together with each tangent frame (a GLSL error in one #ifdef block fails here). Not every
// combination: llvmpipe takes about a second per variant.
TEST(AssetsRender, MaterialVariantsCompile) {
  ASSERT_TRUE(test::ensureContext());
  Scene s;
  s.images.resize(1);
  s.images[0].width = s.images[0].height = 1;
  s.images[0].channels = 4;
  s.images[0].pixels8 = {128, 128, 255, 255};
  Mesh mesh;
  Primitive tri;
  tri.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}};
  tri.normals.assign(3, glm::vec3(0, 0, 1));
  tri.texcoords0 = {{0, 1}, {1, 1}, {1, 0}};
  tri.texcoords1 = tri.texcoords0;
  tri.tangents.assign(3, glm::vec4(1, 0, 0, 1));
  tri.indices = {0, 1, 2};
  constexpr int kFlags = 8;
  auto material = [&](int bits, TangentFrameRequest frame) {
    auto on = [&](int b) { return (bits >> b & 1) != 0; };
    Material m;
    m.base_color_texture.image = 0;
    m.base_color_texture.texcoord = on(0) ? 1 : 0;
    m.base_color_texture.has_uv_transform = on(1);
    m.normal_texture.image = 0;
    m.normal_texture.texcoord = on(2) ? 1 : 0;
    m.normal_texture.has_uv_transform = on(3);
    m.double_sided = on(4);
    m.alpha_mode = on(5) ? AlphaMode::Mask : on(6) ? AlphaMode::Blend
                                                   : AlphaMode::Opaque;
    m.unlit = on(7);
    m.tangent_frame = frame;
    return m;
  };
  std::vector<Material> mats;
  for (int b = 0; b < kFlags; ++b) mats.push_back(material(1 << b, TangentFrameRequest::Auto));
  for (auto frame : {TangentFrameRequest::Worksheet, TangentFrameRequest::Gltf, TangentFrameRequest::Uv})
    mats.push_back(material((1 << kFlags) - 1 - (1 << 5), frame));  // all but MASK (BLEND instead)
  std::set<std::string> variants;
  for (size_t i = 0; i < mats.size(); ++i) {
    s.materials.push_back(mats[i]);
    tri.material = int(i);
    mesh.primitives.push_back(tri);
    variants.insert(shaderKeyFor(tri, &mats[i], EnvKind::BuiltIn, 4, TangentFrameRequest::Auto).defines());
  }
  s.meshes.push_back(mesh);
  s.instances.push_back({0, 0, glm::dmat4(1.0)});
  Renderer r;
  std::string err;
  ASSERT_TRUE(r.init(&err)) << err;
  ASSERT_TRUE(r.setScene(s, settings(4, BackgroundMode::Color), &err)) << err;
  EXPECT_EQ(r.compiledVariants(), int(variants.size()));
  OffscreenTarget target;
  ASSERT_TRUE(target.create(16, 16, 0, &err)) << err;
  r.draw(cameraMatrices(autoCamera(worldBoundingSphere(s), 1.0), 16, 16, r.reversedZ()), target.drawFramebuffer(), 16, 16);
  // Read back before the target goes: llvmpipe still rasterises when draw returns, and
  // destroying its framebuffer then crashes OSMesaDestroyContext at exit.
  const std::vector<uint8_t> px = target.readRgba();
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  EXPECT_EQ(px.size(), size_t(16 * 16 * 4));
}

}  // namespace
}  // namespace gp
