// Panorama to cube (loader/environment/panorama.h): panoramas built analytically here, from the documented
// orientation (docs/environments.md), and the cube read back through the lookup rule of
// conventions.md with OpenGL's own face-selection table, written out again in this file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "environment/panorama.h"

namespace gp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// docs/environments.md: the centre column faces -Z, the column 90 degrees to its right +X,
// the top row +Y.
glm::dvec3 pixelDirection(int i, int j, int width, int height) {
  const double phi = 2.0 * kPi * ((i + 0.5) / width - 0.5);
  const double lat = kPi * (0.5 - (j + 0.5) / height);
  return {std::sin(phi) * std::cos(lat), std::sin(lat), -std::cos(phi) * std::cos(lat)};
}

Image floatPanorama(int width, const std::function<glm::dvec3(int, int, glm::dvec3)>& colour) {
  Image img;
  img.width = width;
  img.height = width / 2;
  img.channels = 3;
  img.pixelsf.resize(size_t(img.width) * size_t(img.height) * 3);
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const glm::dvec3 c = colour(i, j, pixelDirection(i, j, img.width, img.height));
      for (int k = 0; k < 3; ++k) img.pixelsf[(size_t(j) * size_t(img.width) + size_t(i)) * 3 + size_t(k)] = float(c[k]);
    }
  return img;
}

// texture(env, (-d.x, d.y, d.z)) with the face selection of the OpenGL specification
// (table 8.19) and bilinear filtering inside the face; `face` returns the slot used.
glm::dvec3 lookup(const std::array<Image, 6>& faces, glm::dvec3 d, int* face = nullptr) {
  const glm::dvec3 r(-d.x, d.y, d.z);
  const glm::dvec3 a = glm::abs(r);
  int f;
  double sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z) {
    ma = a.x;
    if (r.x > 0) f = 0, sc = -r.z, tc = -r.y;
    else f = 1, sc = r.z, tc = -r.y;
  } else if (a.y >= a.z) {
    ma = a.y;
    if (r.y > 0) f = 2, sc = r.x, tc = r.z;
    else f = 3, sc = r.x, tc = -r.z;
  } else {
    ma = a.z;
    if (r.z > 0) f = 4, sc = r.x, tc = -r.y;
    else f = 5, sc = -r.x, tc = -r.y;
  }
  if (face) *face = f;
  const Image& img = faces[size_t(f)];
  const int n = img.width;
  const double s = std::clamp((sc / ma + 1) / 2 * n - 0.5, 0.0, n - 1.0);
  const double t = std::clamp((tc / ma + 1) / 2 * n - 0.5, 0.0, n - 1.0);
  const int x0 = int(s), y0 = int(t), x1 = std::min(x0 + 1, n - 1), y1 = std::min(y0 + 1, n - 1);
  auto at = [&](int x, int y) {
    const float* p = &img.pixelsf[(size_t(y) * size_t(n) + size_t(x)) * 3];
    return glm::dvec3(p[0], p[1], p[2]);
  };
  return glm::mix(glm::mix(at(x0, y0), at(x1, y0), s - x0), glm::mix(at(x0, y1), at(x1, y1), s - x0), t - y0);
}

// Each pixel's colour is a smooth function of its direction; every face must return it in the
// directions it serves, within 0.03 (bilinear at face edges, where the sampler clamps and the
// face spans the widest angle per texel) and 0.004 on average.
TEST(EnvPanorama, CubeReturnsThePanoramasColourInEveryDirection) {
  auto f = [](glm::dvec3 d) { return glm::dvec3(0.5) + 0.5 * d; };
  const Image pano = floatPanorama(512, [&](int, int, glm::dvec3 d) { return f(d); });
  std::array<Image, 6> faces;
  std::string err;
  ASSERT_TRUE(panoramaToCube(pano, 32, "test", &faces, &err)) << err;
  for (const Image& face : faces) {
    EXPECT_EQ(face.width, 32);
    EXPECT_EQ(face.channels, 3);
    EXPECT_TRUE(face.isFloat());
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  double max_err[6] = {}, sum_err[6] = {};
  int count[6] = {};
  for (int s = 0; s < 60000; ++s) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    int face = 0;
    const glm::dvec3 e = glm::abs(lookup(faces, d, &face) - f(d));
    const double m = std::max({e.x, e.y, e.z});
    max_err[face] = std::max(max_err[face], m);
    sum_err[face] += m;
    ++count[face];
  }
  for (int face = 0; face < 6; ++face) {
    ASSERT_GT(count[face], 0);
    EXPECT_LT(max_err[face], 0.03) << "face " << face;
    EXPECT_LT(sum_err[face] / count[face], 0.004) << "face " << face;
  }
}

// Marked by pixel index, not by direction: the centre column red, the column a quarter turn
// to its right green, the top rows blue.
TEST(EnvPanorama, OrientationCentreColumnRightColumnAndTopRow) {
  const int w = 512, h = 256;
  const Image pano = floatPanorama(w, [&](int i, int j, glm::dvec3) {
    if (j < 6) return glm::dvec3(0, 0, 1);
    if (std::abs(j - h / 2) < 8 && std::abs(i - w / 2) < 8) return glm::dvec3(1, 0, 0);
    if (std::abs(j - h / 2) < 8 && std::abs(i - 3 * w / 4) < 8) return glm::dvec3(0, 1, 0);
    return glm::dvec3(0.0);
  });
  std::array<Image, 6> faces;
  std::string err;
  ASSERT_TRUE(panoramaToCube(pano, 64, "test", &faces, &err)) << err;
  int face = -1;
  const glm::dvec3 minus_z = lookup(faces, {0, 0, -1}, &face);
  EXPECT_EQ(face, 5) << "world -Z is the nz slot";
  EXPECT_GT(minus_z.x, 0.9);
  EXPECT_LT(minus_z.y + minus_z.z, 0.05);
  const glm::dvec3 plus_x = lookup(faces, {1, 0, 0}, &face);
  EXPECT_EQ(face, 1) << "world +X is the nx slot";
  EXPECT_GT(plus_x.y, 0.9);
  EXPECT_LT(plus_x.x + plus_x.z, 0.05);
  const glm::dvec3 up = lookup(faces, {0, 1, 0}, &face);
  EXPECT_EQ(face, 2);
  EXPECT_GT(up.z, 0.9);
  for (glm::dvec3 d : {glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0)})
    EXPECT_LT(glm::length(lookup(faces, d)), 0.01) << "unmarked direction " << d.x << "," << d.y << "," << d.z;
}

// One-pixel stripes in every column: toward the poles the columns crowd together and the true
// average is 0.5. Two samples per texel would return 0 or 1 wherever they happened to fall.
TEST(EnvPanorama, PolesDoNotAlias) {
  const Image pano = floatPanorama(1024, [](int i, int, glm::dvec3) { return glm::dvec3(i % 2); });
  std::array<Image, 6> faces;
  std::string err;
  ASSERT_TRUE(panoramaToCube(pano, 64, "test", &faces, &err)) << err;
  for (int f : {2, 3}) {
    double worst = 0.0;
    for (int y = 16; y < 48; ++y)
      for (int x = 16; x < 48; ++x) worst = std::max(worst, std::abs(faces[size_t(f)].pixelsf[(size_t(y) * 64 + size_t(x)) * 3] - 0.5));
    EXPECT_LT(worst, 0.06) << "face " << f;
  }
}

TEST(EnvPanorama, LdrPanoramaIsFilteredInLinearLight) {
  Image pano;
  pano.width = 64;
  pano.height = 32;
  pano.channels = 3;
  pano.srgb = true;
  pano.pixels8.assign(64 * 32 * 3, 188);  // sRGB 188 is linear 0.5029
  std::array<Image, 6> faces;
  std::string err;
  ASSERT_TRUE(panoramaToCube(pano, 8, "test", &faces, &err)) << err;
  EXPECT_NEAR(faces[4].pixelsf[100], 0.5029, 1e-3);
}

TEST(EnvPanorama, RefusesImagesThatAreNotTwoToOne) {
  Image img;
  img.width = img.height = 16;
  img.channels = 3;
  img.pixelsf.assign(16 * 16 * 3, 0.0f);
  std::array<Image, 6> faces;
  std::string err;
  EXPECT_FALSE(panoramaToCube(img, 8, "sky.hdr", &faces, &err));
  EXPECT_EQ(err, "sky.hdr: a panorama must be 2:1 equirectangular; this image is 16x16");
}

TEST(EnvPanorama, DirectionAndCoordinatesAreInverse) {
  EXPECT_NEAR(glm::distance(panoramaDirection(0.5, 0.5), glm::dvec3(0, 0, -1)), 0.0, 1e-12);
  EXPECT_NEAR(glm::distance(panoramaDirection(0.75, 0.5), glm::dvec3(1, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(glm::distance(panoramaDirection(0.3, 0.0), glm::dvec3(0, 1, 0)), 0.0, 1e-12);
  const glm::dvec2 uv = panoramaCoordinates(panoramaDirection(0.1234, 0.77));
  EXPECT_NEAR(uv.x, 0.1234, 1e-12);
  EXPECT_NEAR(uv.y, 0.77, 1e-12);
}

TEST(EnvPanorama, PanoramaPathsByExtension) {
  EXPECT_TRUE(isPanoramaPath("a/sky.hdr"));
  EXPECT_TRUE(isPanoramaPath("SKY.EXR"));
  EXPECT_TRUE(isPanoramaPath("p.jpg"));
  EXPECT_TRUE(isPanoramaPath("p.png"));
  EXPECT_FALSE(isPanoramaPath("samples/nissibeach"));
  EXPECT_FALSE(isPanoramaPath("scene.gltf"));
}

}  // namespace
}  // namespace gp
