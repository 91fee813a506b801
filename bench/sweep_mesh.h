// Sphere meshes for the error-against-time sweep, generated in memory.
#pragma once

#include "scene.h"

namespace gp::bench {

// The recursively subdivided regular tetrahedron: vertices (0,0,1), (0,0.942809,-0.333333),
// (-0.816497,-0.471405,-0.333333), (0.816497,-0.471405,-0.333333); each level splits every
// triangle in four, midpoints pushed onto the unit sphere. 4 * 4^level triangles, counter-
// clockwise seen from outside, normals = positions, TEXCOORD_0 from the samples' spherical
// mapping (triangles across the u seam get copies of their vertices with u + 1).
Primitive tetraSphere(int level);

// A unit UV sphere of `segments` x `rings`, laid out as the samples' mesh (seam vertices
// duplicated, one pole vertex per segment with u at the segment middle).
Primitive uvSphere(int segments, int rings);

}  // namespace gp::bench
