// The CPU reference renderer (viewer/reference) against answers known without it: the
// orientation cube map's solid faces (tests/data/orientation/README.md) and the texels of
// the worksheet's faces.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "loader.h"
#include "orientation_cases.h"
#include "reference/cpu_renderer.h"
#include "run_cli.h"
#include "test_files.h"

namespace gp {
namespace {

Scene load(const std::string& rel) {
  Scene scene;
  LoadError e;
  EXPECT_TRUE(loadScene(std::string(GP_SOURCE_DIR) + "/" + rel, LoadOptions{}, &scene, &e)) << e.message;
  return scene;
}

// The test's own sRGB formulas, so that expectations do not come from the renderer.
double decode(int v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
int encode(double l) {
  const double e = l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
  return int(std::lround(e * 255.0));
}

CameraPose lookAlong(glm::dvec3 eye, glm::dvec3 dir, glm::dvec3 up, double fov_deg = 1.0) {
  return test::lookAlong(eye, dir, up, fov_deg, 100.0);
}

struct Rendered {
  ReferenceImage img;
  glm::ivec4 centre() const {
    const uint8_t* p = &img.rgba[(size_t(img.height / 2) * size_t(img.width) + size_t(img.width / 2)) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
};

Rendered render(const Scene& scene, int part, const CameraPose& pose, int size = 9, int ssaa = 1) {
  SphereFit fit;
  std::string err;
  Rendered r;
  EXPECT_TRUE(fitSphere(scene, 1e-3, &fit, &err)) << err;
  RenderSettings s;
  s.part = part;
  EXPECT_TRUE(renderReference(scene, fit, s, pose, size, size, ssaa, &r.img, &err)) << err;
  return r;
}

using test::kFace;

TEST(ReferenceRenderer, FitsTheSampleSphere) {
  const Scene scene = load("samples/worksheet/worksheet.gltf");
  SphereFit fit;
  std::string err;
  ASSERT_TRUE(fitSphere(scene, 1e-3, &fit, &err)) << err;
  EXPECT_NEAR(fit.radius, 1.0, 1e-6);
  EXPECT_NEAR(glm::length(fit.center), 0.0, 1e-6);
  EXPECT_LT(fit.max_deviation, 1e-6);
}

Scene oneMesh(std::vector<glm::vec3> positions, std::vector<glm::vec3> normals, std::vector<uint32_t> indices) {
  Scene scene;
  scene.file = "shape.gltf";
  Mesh mesh;
  Primitive prim;
  prim.path = "meshes[0].primitives[0]";
  prim.positions = std::move(positions);
  prim.normals = std::move(normals);
  prim.indices = std::move(indices);
  mesh.primitives.push_back(prim);
  scene.meshes.push_back(mesh);
  MeshInstance inst;
  inst.mesh = 0;
  scene.instances.push_back(inst);
  return scene;
}

constexpr double kPiD = 3.14159265358979323846;

// The 12 triangles of the box whose corner i is (x, y, z) = (bit 0, bit 1, bit 2) of i,
// counter-clockwise seen from outside.
std::vector<uint32_t> closedBox() {
  std::vector<uint32_t> idx;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const uint32_t a = 1u << ((axis + 1) % 3), b = 1u << ((axis + 2) % 3), o = side ? 1u << axis : 0u;
      const uint32_t q[4] = {o, o | a, o | a | b, o | b};
      // (a, b, axis) is a right-handed triple: q runs counter-clockwise seen from +axis.
      if (side) idx.insert(idx.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
      else idx.insert(idx.end(), {q[0], q[2], q[1], q[0], q[3], q[2]});
    }
  return idx;
}

TEST(ReferenceRenderer, RefusesAGeometryThatIsNotASphere) {
  // An octahedron stretched along x: its vertices are at 2 and 1 from the centroid.
  const std::vector<glm::vec3> p = {{2, 0, 0}, {-2, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const std::vector<uint32_t> idx = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  SphereFit fit;
  std::string err;
  EXPECT_FALSE(fitSphere(oneMesh(p, p, idx), 1e-3, &fit, &err));
  EXPECT_NE(err.find("shape.gltf: meshes[0].primitives[0]: the geometry is not a sphere"), std::string::npos) << err;
  // A box's corners are equidistant from its centre, but its flat normals are not radial.
  std::vector<glm::vec3> corners, flat;
  for (int i = 0; i < 8; ++i) {
    corners.push_back(glm::vec3(i & 1 ? 2.0f : -2.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f));
    flat.push_back(glm::vec3(i & 1 ? 1.0f : -1.0f, 0.0f, 0.0f));
  }
  const std::vector<uint32_t> box = closedBox();
  err.clear();
  EXPECT_FALSE(fitSphere(oneMesh(corners, flat, box), 1e-3, &fit, &err));
  EXPECT_NE(err.find("normals"), std::string::npos) << err;
  // The same corners with radial normals are a (coarse) sphere: accepted.
  std::vector<glm::vec3> radial;
  for (const auto& c : corners) radial.push_back(glm::normalize(c));
  EXPECT_TRUE(fitSphere(oneMesh(corners, radial, box), 1e-3, &fit, &err)) << err;
  EXPECT_NEAR(fit.radius, std::sqrt(6.0), 1e-6);
}

// A UV sphere as third-party generators write it (three.js SphereGeometry, and others
// alike): rings 0..rings of segments + 1 vertices each (the seam repeated), each pole vertex
// repeated once per segment, positions computed in double and stored as float, so that the
// south pole's copies differ in their last bits (sin(pi) is 1.2e-16, not 0) while the north
// pole's are equal. `theta_end` below pi leaves the sphere open (a cap, a hemisphere).
Scene thirdPartyUvSphere(int segments, int rings, double theta_end = kPiD) {
  std::vector<glm::vec3> p, n;
  std::vector<uint32_t> idx;
  for (int iy = 0; iy <= rings; ++iy)
    for (int ix = 0; ix <= segments; ++ix) {
      const double u = double(ix) / segments, theta = theta_end * iy / rings;
      const glm::dvec3 d(-std::cos(u * 2.0 * kPiD) * std::sin(theta), std::cos(theta),
                         std::sin(u * 2.0 * kPiD) * std::sin(theta));
      p.push_back(glm::vec3(d));
      n.push_back(glm::vec3(glm::normalize(d)));
    }
  const bool closed = theta_end >= kPiD;
  for (int iy = 0; iy < rings; ++iy)
    for (int ix = 0; ix < segments; ++ix) {
      const uint32_t row = uint32_t(segments + 1);
      const uint32_t a = uint32_t(iy) * row + uint32_t(ix) + 1, b = uint32_t(iy) * row + uint32_t(ix);
      const uint32_t c = uint32_t(iy + 1) * row + uint32_t(ix), d = uint32_t(iy + 1) * row + uint32_t(ix) + 1;
      if (iy != 0) idx.insert(idx.end(), {a, b, d});
      if (iy != rings - 1 || !closed) idx.insert(idx.end(), {b, c, d});
    }
  return oneMesh(p, n, idx);
}

TEST(ReferenceRenderer, FitsAUvSphereWithRepeatedPoles) {
  const Scene scene = thirdPartyUvSphere(128, 64);
  ASSERT_EQ(scene.meshes[0].primitives[0].positions.size(), 8385u);
  SphereFit fit;
  std::string err;
  ASSERT_TRUE(fitSphere(scene, 1e-3, &fit, &err)) << err;
  EXPECT_NEAR(glm::length(fit.center), 0.0, 1e-6);
  EXPECT_NEAR(fit.radius, 1.0, 1e-6);
  EXPECT_LT(fit.max_deviation, 1e-6);
}

TEST(ReferenceRenderer, FitsASphereUnderATransformedNode) {
  Scene scene = thirdPartyUvSphere(64, 32);
  const glm::dvec3 t(3.0, -2.0, 5.0);
  scene.instances[0].world = glm::translate(glm::dmat4(1.0), t) *
                             glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1, 2, 3))) *
                             glm::scale(glm::dmat4(1.0), glm::dvec3(2.5));
  SphereFit fit;
  std::string err;
  ASSERT_TRUE(fitSphere(scene, 1e-3, &fit, &err)) << err;
  EXPECT_NEAR(glm::distance(fit.center, t), 0.0, 1e-5);
  EXPECT_NEAR(fit.radius, 2.5, 1e-5);
}

TEST(ReferenceRenderer, FitsASubdividedTetrahedron) {
  // A regular tetrahedron, each face split into 4 three times, every vertex pushed out to
  // the unit sphere: 256 triangles, vertices unevenly spread (crowded near the corners).
  std::vector<glm::vec3> tri;
  const glm::vec3 v[4] = {glm::normalize(glm::vec3(1, 1, 1)), glm::normalize(glm::vec3(1, -1, -1)),
                          glm::normalize(glm::vec3(-1, 1, -1)), glm::normalize(glm::vec3(-1, -1, 1))};
  for (const auto& f : {glm::ivec3(0, 1, 2), glm::ivec3(0, 3, 1), glm::ivec3(0, 2, 3), glm::ivec3(1, 3, 2)})
    tri.insert(tri.end(), {v[f.x], v[f.y], v[f.z]});
  for (int level = 0; level < 3; ++level) {
    std::vector<glm::vec3> next;
    for (size_t t = 0; t < tri.size(); t += 3) {
      const glm::vec3 a = tri[t], b = tri[t + 1], c = tri[t + 2];
      const glm::vec3 ab = glm::normalize(a + b), bc = glm::normalize(b + c), ca = glm::normalize(c + a);
      next.insert(next.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    tri = std::move(next);
  }
  std::vector<uint32_t> idx(tri.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = uint32_t(i);
  Scene scene = oneMesh(tri, tri, idx);
  scene.instances[0].world = glm::translate(glm::dmat4(1.0), glm::dvec3(0.5, 0.25, -1.0));
  SphereFit fit;
  std::string err;
  ASSERT_TRUE(fitSphere(scene, 1e-3, &fit, &err)) << err;
  EXPECT_NEAR(glm::distance(fit.center, glm::dvec3(0.5, 0.25, -1.0)), 0.0, 1e-6);
  EXPECT_NEAR(fit.radius, 1.0, 1e-6);
}

TEST(ReferenceRenderer, RefusesACubeAnEllipsoidAndAHemisphere) {
  SphereFit fit;
  std::string err;
  // A unit cube as exporters write it: 24 vertices, flat normals. Its corners lie on a sphere.
  std::vector<glm::vec3> p, n;
  std::vector<uint32_t> idx;
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      glm::vec3 normal(0.0f), u(0.0f), w(0.0f);
      normal[axis] = sign;
      u[(axis + 1) % 3] = 1.0f;
      w[(axis + 2) % 3] = 1.0f;
      const uint32_t base = uint32_t(p.size());
      for (const auto& c : {-u - w, u - w, u + w, -u + w}) {
        p.push_back(normal + c);
        n.push_back(normal);
      }
      // Counter-clockwise seen from outside.
      if (sign > 0) idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      else idx.insert(idx.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
  EXPECT_FALSE(fitSphere(oneMesh(p, n, idx), 1e-3, &fit, &err));
  EXPECT_NE(err.find("shape.gltf: meshes[0].primitives[0]: the geometry is not a sphere"), std::string::npos) << err;

  // A sphere scaled 1.05 along x by its node: an ellipsoid.
  Scene ellipsoid = thirdPartyUvSphere(64, 32);
  ellipsoid.instances[0].world = glm::scale(glm::dmat4(1.0), glm::dvec3(1.05, 1.0, 1.0));
  err.clear();
  EXPECT_FALSE(fitSphere(ellipsoid, 1e-3, &fit, &err));
  EXPECT_NE(err.find("a vertex is off by"), std::string::npos) << err;

  // The upper half of a sphere, open at the equator: every vertex on the unit sphere,
  // radial normals, but half the sphere is not there.
  err.clear();
  EXPECT_FALSE(fitSphere(thirdPartyUvSphere(64, 16, kPiD / 2.0), 1e-3, &fit, &err));
  EXPECT_NE(err.find("the geometry is not a sphere"), std::string::npos) << err;
  EXPECT_NE(err.find("50.0 % of the sphere"), std::string::npos) << err;
}

// The background at the image centre// The background at the image centre is the texel in the camera's forward direction: aim
// at the centre of texel (col, row) of the px face of the worksheet map and expect it exactly.
TEST(ReferenceRenderer, BackgroundCentreIsTheForwardTexel) {
  const Scene scene = load("samples/worksheet/worksheet.gltf");
  const Image& px = scene.environment->faces[0];
  ASSERT_EQ(px.width, 256);
  for (glm::ivec2 texel : {glm::ivec2(80, 48), glm::ivec2(200, 170), glm::ivec2(10, 10)}) {
    // +X face of the lookup frame: s = (-c.z / c.x + 1) / 2, t = (-c.y / c.x + 1) / 2.
    const double s = (texel.x + 0.5) / 256.0, t = (texel.y + 0.5) / 256.0;
    const glm::dvec3 c(1.0, -(2.0 * t - 1.0), -(2.0 * s - 1.0));
    const glm::dvec3 d = glm::normalize(glm::dvec3(-c.x, c.y, c.z));  // world direction
    // From well outside the sphere, looking away from it.
    const Rendered r = render(scene, 2, lookAlong({0.0, 0.0, 10.0}, d, {0, 1, 0}, 0.01));
    const uint8_t* e = &px.pixels8[(size_t(texel.y) * 256 + size_t(texel.x)) * 3];
    EXPECT_EQ(r.centre(), glm::ivec4(e[0], e[1], e[2], 255)) << "texel " << texel.x << "," << texel.y;
  }
}

// The six axis directions land on the six face centres: the border between the face's full
// (upper) and half-value (lower) halves, so the centre pixel is their mean in linear light.
// Seen from the origin, inside the sphere, whose back faces are culled as on the GL path.
TEST(ReferenceRenderer, AxisDirectionsLandOnFaceCentres) {
  const Scene scene = load("tests/data/orientation/orientation.gltf");
  for (const auto& c : test::kAxisCases) {
    const Rendered r = render(scene, 2, lookAlong({0, 0, 0}, c.dir, c.up, 0.01));
    glm::ivec4 expected(0, 0, 0, 255);
    for (int k = 0; k < 3; ++k)
      expected[k] = kFace[c.face][k] ? encode(0.5 * (decode(255) + decode(128))) : 0;
    EXPECT_EQ(r.centre(), expected) << "face " << c.face;
    // Tilted toward the face's image up (rows 0..31) it is the full value; toward its
    // image down, the half value.
    const Rendered up = render(scene, 2, lookAlong({0, 0, 0}, c.dir + 0.2 * c.up, c.up, 0.01));
    const Rendered down = render(scene, 2, lookAlong({0, 0, 0}, c.dir - 0.2 * c.up, c.up, 0.01));
    EXPECT_EQ(glm::ivec3(up.centre()), kFace[c.face]) << "face " << c.face;
    EXPECT_EQ(glm::ivec3(down.centre()), kFace[c.face] * 128 / 255) << "face " << c.face;
  }
}

// The white notch (top-left 16x16 texels) lies toward the cube corners of the README.
TEST(ReferenceRenderer, FaceMarkersLieTowardTheExpectedCorners) {
  const Scene scene = load("tests/data/orientation/orientation.gltf");
  const glm::dvec3 corners[6] = {{-1, 1, 1}, {1, 1, -1}, {1, 1, -1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, -1}};
  const glm::dvec3 axes[6] = {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    // 90 % of the way from the face centre to the corner: inside the 16-texel notch (75 %+).
    const glm::dvec3 d = axes[f] + 0.9 * (corners[f] - axes[f]);
    const glm::dvec3 up = std::abs(d.y) > 0.9 * glm::length(d) ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
    const Rendered r = render(scene, 2, lookAlong({0, 0, 0}, d, up, 0.01));
    EXPECT_EQ(glm::ivec3(r.centre()), glm::ivec3(255)) << "face " << f;
  }
}

// The centre of a mirror sphere seen head-on reflects the direction back to the camera.
TEST(ReferenceRenderer, MirrorCentreReflectsTowardTheCamera) {
  const Scene orientation = load("tests/data/orientation/orientation.gltf");
  // From +Z the reflection at the centre is +Z: pz (blue); from -Z it is nz (yellow). A
  // slight tilt upward keeps the lookup in the faces' upper halves.
  const Rendered front = render(orientation, 3, lookAlong({0, 0.5, 5}, {0, -0.5, -5}, {0, 1, 0}, 30.0), 65);
  const Rendered back = render(orientation, 3, lookAlong({0, 0.5, -5}, {0, -0.5, 5}, {0, 1, 0}, 30.0), 65);
  EXPECT_EQ(glm::ivec3(front.centre()), kFace[4]);
  EXPECT_EQ(glm::ivec3(back.centre()), kFace[5]);

  // On the worksheet map, the reflected texel is the one toward the eye, exactly.
  const Scene ws = load("samples/worksheet/worksheet.gltf");
  const glm::dvec3 e = glm::normalize(glm::dvec3(0.3, 0.2, 1.0));
  const Rendered r = render(ws, 3, lookAlong(5.0 * e, -e, {0, 1, 0}, 30.0), 65);
  const glm::dvec3 c(-e.x, e.y, e.z);  // lookup frame: +Z face, s = (c.x/c.z + 1)/2, t = (-c.y/c.z + 1)/2
  const int col = int((c.x / c.z + 1.0) * 0.5 * 256.0), row = int((-c.y / c.z + 1.0) * 0.5 * 256.0);
  const Image& pz = ws.environment->faces[4];
  const uint8_t* texel = &pz.pixels8[(size_t(row) * 256 + size_t(col)) * 3];
  // Inside a flat grid cell (not on its 1-texel lines), so bilinear filtering is exact.
  ASSERT_NE(col % 32, 0);
  ASSERT_NE(col % 32, 31);
  ASSERT_NE(row % 32, 0);
  ASSERT_NE(row % 32, 31);
  EXPECT_EQ(glm::ivec3(r.centre()), glm::ivec3(texel[0], texel[1], texel[2]));
}

// Orthographic: rays start on the near plane and all run along the forward axis, so the
// background is the forward texel everywhere and the mirror's centre reflects straight back.
TEST(ReferenceRenderer, OrthographicCamera) {
  const Scene scene = load("tests/data/orientation/orientation.gltf");
  CameraPose pose = lookAlong({0, 0.2, 5}, {0, 0, -1}, {0, 1, 0});
  pose.camera.type = Camera::Type::Orthographic;
  pose.camera.ymag = pose.camera.xmag = 2.0;
  pose.camera.znear = 0.1;
  pose.camera.zfar = 20.0;
  const Rendered r = render(scene, 3, pose, 33);
  // Centre ray at y = 0.2 hits the sphere, tilted up: the reflection is +Z tilted up, pz's upper half.
  EXPECT_EQ(glm::ivec3(r.centre()), kFace[4]);
  // A corner ray misses: the forward direction -Z, nz's face centre (the mean of its halves).
  const uint8_t* corner = &r.img.rgba[0];
  const int mean = encode(0.5 * (decode(255) + decode(128)));
  EXPECT_EQ(glm::ivec3(corner[0], corner[1], corner[2]), glm::ivec3(mean, mean, 0));
  EXPECT_EQ(r.img.coverage[0], 0);
}

TEST(ReferenceRenderer, TransparentBackgroundHasCoverageAlpha) {
  const Scene scene = load("tests/data/orientation/orientation.gltf");
  SphereFit fit;
  std::string err;
  ASSERT_TRUE(fitSphere(scene, 1e-3, &fit, &err));
  RenderSettings s;
  s.part = 3;
  s.background.mode = BackgroundMode::Transparent;
  ReferenceImage img;
  ASSERT_TRUE(renderReference(scene, fit, s, lookAlong({0, 0, 5}, {0, 0, -1}, {0, 1, 0}, 30.0), 64, 64, 4, &img, &err));
  int partial = 0, full = 0;
  for (size_t i = 0; i < img.coverage.size(); ++i) {
    EXPECT_EQ(img.rgba[i * 4 + 3], img.coverage[i]);
    partial += img.coverage[i] > 0 && img.coverage[i] < 255;
    full += img.coverage[i] == 255;
  }
  EXPECT_EQ(img.rgba[3], 0);  // corner: background
  EXPECT_GT(partial, 20);  // the silhouette is antialiased by the 4 x 4 rays
  // Sphere of angular radius asin(1/5) in a 30-degree field: ~pi (64 * tan(asin 0.2) / (2 tan 15))^2.
  const double r_px = 32.0 * std::tan(std::asin(0.2)) / std::tan(glm::radians(15.0));
  EXPECT_NEAR(full + 0.5 * partial, 3.14159 * r_px * r_px, 0.03 * 3.14159 * r_px * r_px);
}

// The command line on such a sphere, as a file: the whole path of the report (exit 0, not 5).
TEST(ReferenceRenderer, CommandLineRendersAThirdPartyUvSphere) {
  const Primitive prim = thirdPartyUvSphere(128, 64).meshes[0].primitives[0];
  const std::filesystem::path dir = test::scratchDir("reference", "uv_sphere");
  std::ofstream bin(dir / "sphere.bin", std::ios::binary);
  const size_t vbytes = prim.positions.size() * sizeof(glm::vec3), ibytes = prim.indices.size() * 4;
  bin.write(reinterpret_cast<const char*>(prim.positions.data()), std::streamsize(vbytes));
  bin.write(reinterpret_cast<const char*>(prim.normals.data()), std::streamsize(vbytes));
  bin.write(reinterpret_cast<const char*>(prim.indices.data()), std::streamsize(ibytes));
  bin.close();
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& q : prim.positions) {
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  char bounds[160];
  std::snprintf(bounds, sizeof bounds, "\"min\": [%.9g, %.9g, %.9g], \"max\": [%.9g, %.9g, %.9g]", lo.x, lo.y,
                lo.z, hi.x, hi.y, hi.z);
  const std::string n = std::to_string(prim.positions.size()), v = std::to_string(vbytes);
  std::ofstream(dir / "sphere.gltf")
      << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": )"
      << n << R"(, "type": "VEC3", )" << bounds << R"(},
                {"bufferView": 1, "componentType": 5126, "count": )"
      << n << R"(, "type": "VEC3"},
                {"bufferView": 2, "componentType": 5125, "count": )"
      << prim.indices.size() << R"(, "type": "SCALAR"}],
  "bufferViews": [{"buffer": 0, "byteLength": )"
      << v << R"(}, {"buffer": 0, "byteOffset": )" << v
      << R"(, "byteLength": )" << v << R"(}, {"buffer": 0, "byteOffset": )" << 2 * vbytes << R"(, "byteLength": )"
      << ibytes << R"(}],
  "buffers": [{"byteLength": )"
      << 2 * vbytes + ibytes << R"(, "uri": "sphere.bin"}]})";
  const std::string out = (dir / "sphere.png").string();
  const test::CliResult r =
      test::runCli("render " + (dir / "sphere.gltf").string() + " --renderer cpu --size 32 --ssaa 1 -o " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out));
}

// --renderer cpu creates no GL context and refuses a triangle with exit 5.
TEST(ReferenceRenderer, CommandLine) {
  const std::string out = std::string(GP_BINARY_DIR) + "/reference_cli_test.png";
  const test::CliResult r = test::runCli(std::string("render ") + GP_SOURCE_DIR +
                                         "/samples/worksheet/worksheet.gltf --renderer cpu --size 32 --ssaa 2"
                                         " --timings -o " +
                                         out);
  const std::string& text = r.output;
  EXPECT_EQ(r.code, 0) << text;
  EXPECT_NE(text.find("\"gl_context\": 0,"), std::string::npos) << text;
  EXPECT_TRUE(std::ifstream(out).good());

  // One triangle, buffer as a data URI: positions (0,0,0) (1,0,0) (0,1,0).
  const std::string gltf = std::string(GP_BINARY_DIR) + "/reference_triangle.gltf";
  std::ofstream(gltf) << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
  const int rc = std::system((std::string(GP_CLI) + " render " + gltf + " --renderer cpu -q -o " +
                              GP_BINARY_DIR + "/reference_triangle.png 2>/dev/null")
                                 .c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 5);
}

}  // namespace
}  // namespace gp
