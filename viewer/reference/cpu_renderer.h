// The reference renderer: an independent CPU ground truth for the worksheet's four parts on
// a sphere. Per pixel an analytic ray-sphere intersection (exact normal, exact spherical
// texture coordinate, exact reflection), K x K sub-pixel rays averaged in linear light,
// bilinear mip-0 texture sampling, all in double precision. It shares no shading code with
// the GLSL path and needs no GL context.
#pragma once

#include <string>
#include <vector>

#include "render/camera.h"
#include "plan/settings.h"
#include "scene.h"

namespace gp {

// The sphere a scene's geometry describes, in world space.
struct SphereFit {
  glm::dvec3 center{0.0};
  double radius = 0.0;
  double max_deviation = 0.0;  // largest |distance - radius| over the vertices, world units
  int mesh_instance = -1;      // the instance that carries it
  int primitive = -1;          // its primitive (the material comes from it)
};

// Fits a sphere to the world-space vertices of every drawn primitive: centre = the
// least-squares sphere through the distinct positions (repeated or crowded vertices do not
// move it), radius = their mean distance from it. False + `err` (a sentence naming the file)
// when a vertex is off by more than `tolerance` * radius, when the triangles do not close the
// sphere around that centre (a hemisphere, a cap, a hole), when a vertex normal is more than
// 8 degrees off the radial direction, when there is no geometry, or when primitives use
// different materials or transforms.
bool fitSphere(const Scene& scene, double tolerance, SphereFit* out, std::string* err);

struct ReferenceImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;    // sRGB-encoded RGBA8, top row first, alpha as the GL path
  std::vector<uint8_t> coverage;  // share of sub-pixel rays that hit the sphere, 0..255
};

// Renders `scene` (its sphere from fitSphere) through `pose` at width x height with ssaa x
// ssaa rays per pixel (1 = through the pixel centre), for settings.part and .background as
// the GL path does. False + `err` for a tangent frame the reference cannot compute (a glTF
// TANGENT attribute).
bool renderReference(const Scene& scene, const SphereFit& sphere, const RenderSettings& settings,
                     const CameraPose& pose, int width, int height, int ssaa, ReferenceImage* out,
                     std::string* err);

// The built-in default environment of shaders/preview.frag (builtinEnvironment), ported to
// double: linear radiance for a unit world direction. Kept in sync with the shader by test.
glm::dvec3 builtinEnvironmentReference(const glm::dvec3& d);

// Bilinear mip-0 lookup of a cube map in the lookup frame c (OpenGL face selection and
// (s, t) mapping, faces top row first, clamped at face edges), in linear light.
glm::dvec3 sampleCubeReference(const Environment& env, const glm::dvec3& c);

// The environment radiance for a world direction: the cube map through
// transpose(R(q)) * (-d.x, d.y, d.z) times intensity, the built-in sky, or `background_linear`.
glm::dvec3 environmentReference(const Scene& scene, const glm::dvec3& d,
                                const glm::dvec3& background_linear);

}  // namespace gp
