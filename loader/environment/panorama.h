// Equirectangular panoramas as environments: resampled once, on the CPU, into the six cube
// faces that the lookup rule of conventions.md reads (docs/environments.md). No GL.
#pragma once

#include <array>
#include <functional>
#include <string>

#include <glm/glm.hpp>

#include "scene.h"

namespace gp {

// The panorama's orientation: the world direction of panorama coordinate (u, v) in [0, 1]^2
// ((0, 0) = top-left corner). The centre column u = 0.5 faces world -Z, u = 0.75 faces +X
// (90 degrees to the right, seen from inside), u = 0.25 faces -X, the top row faces +Y.
glm::dvec3 panoramaDirection(double u, double v);

// The inverse of panoramaDirection for a unit direction `d`: u in [0, 1), v in [0, 1].
glm::dvec2 panoramaCoordinates(const glm::dvec3& d);

// The direction in OpenGL cube-map coordinates of face coordinates (sc, tc) in [-1, 1]^2 of GL
// face slot `face` (0..5 = +X..-Z); tc = -1 is the face image's top row. Not normalised.
glm::dvec3 cubeFaceDirection(int face, double sc, double tc);

// Runs task(0) .. task(5), one face each, on up to hardware_concurrency() threads; returns
// when all are done. `task` must be safe to run concurrently for different faces.
void forEachFace(const std::function<void(int)>& task);

// True when `path` names a panorama file for --env: .hdr, .exr, .png, .jpg or .jpeg.
bool isPanoramaPath(const std::string& path);

// Resamples a 2:1 panorama (float, or 8-bit sRGB taken to linear light) into six linear float
// RGB faces of face_size^2 in GL face slots, such that the lookup rule returns the panorama's
// colour in each world direction. Each cube texel averages an adaptive grid of bilinear samples
// over its solid angle (denser where the panorama is dense, near the poles). False + `err`
// (starting with `what`) when the image is not 2:1 or face_size < 1.
bool panoramaToCube(const Image& panorama, int face_size, const std::string& what,
                    std::array<Image, 6>* faces, std::string* err);

// Reads a panorama file through the image module and resamples it as panoramaToCube does;
// face_size 0 means the panorama's width / 4. False + `err` naming the file on failure.
bool loadPanoramaEnvironment(const std::string& path, int face_size, Environment* env,
                             std::string* err);

}  // namespace gp
