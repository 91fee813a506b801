// `gltf-preview info SCENE`: what the tool makes of a file, as one JSON object on stdout.
#pragma once

#include <string>

#include "options.h"
#include "scene.h"

namespace gp {

// The JSON text of `info` for a loaded scene: counts, image sizes, extensions, world
// bounds, each primitive's tangent frame and full shader defines and the background quad's
// (null when it is not drawn), for the render settings of `options` (renderSettings: part,
// tangent frame, background, exposure, tone map, roughness), and the warnings. Pure: no GL, no I/O.
std::string sceneInfoJson(const Scene& scene, const Options& options);

// Runs `info` for options.inputs (exactly one SCENE): prints the JSON and returns the exit
// code of render (0; 1 usage; 2 input; 5 unsupported), with the reason on stderr.
int infoCommand(const Options& options);

}  // namespace gp
