// Per-vertex tangents generated from POSITION, NORMAL and TEXCOORD_0: the Uv tangent frame.
// CPU only, no GL.
#pragma once

#include <vector>

#include "scene.h"

namespace gp {

// One tangent per vertex of `prim` (xyz unit, orthogonal to the normal; w = +-1 such that
// cross(normal, xyz) * w points image-up, along -dP/dv, since glTF's v runs down the image).
// Empty when `prim` has no TEXCOORD_0. Triangles with degenerate UVs are left out; a vertex
// no usable triangle reaches gets any unit perpendicular to its normal and w = +1.
// Not MikkTSpace (Debian packages none): vertices are not split, see docs/numerics.md.
std::vector<glm::vec4> generateUvTangents(const Primitive& prim);

// The same from texture coordinate set `texcoord` (0: TEXCOORD_0, 1: TEXCOORD_1), the set a
// normal map reads: the loader's uv_tangents, and the renderer's for a scene without them.
std::vector<glm::vec4> generateUvTangents(const Primitive& prim, int texcoord);

}  // namespace gp
