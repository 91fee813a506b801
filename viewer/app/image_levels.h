// The plan's image levels (viewer/plan/levels.h) for the options of render and thumbnail:
// the cameras --camera picks, at --size times --ssaa samples.
#pragma once

#include <vector>

#include "options.h"
#include "plan/levels.h"
#include "scene.h"

namespace gp {

// The views of `options` for `scene`; empty when its cameras cannot be chosen (the render
// reports that itself) or the size is not set.
std::vector<LevelView> levelViews(const Scene& scene, const Options& options);

// finestUsefulLevels over levelViews: how many times the loader halves each image.
std::vector<int> imageLevels(const Scene& scene, const Options& options);

}  // namespace gp
