#include "image_levels.h"

#include "plan/camera.h"

namespace gp {

std::vector<LevelView> levelViews(const Scene& scene, const Options& o) {
  std::vector<LevelView> views;
  if (o.width <= 0 || o.height <= 0) return views;
  std::vector<NamedPose> poses;
  std::string err;
  if (!selectCameras(scene, o.camera, double(o.width) / double(o.height), &poses, &err)) return views;
  // The context may lower --ssaa (its largest framebuffer): fewer samples only coarsen
  // what a sample reads, so the requested factor bounds the levels from below.
  const int ssaa = glSsaa(o);
  for (const NamedPose& np : poses) {
    const CameraMatrices m = cameraMatrices(np.pose, o.width * ssaa, o.height * ssaa, true);
    views.push_back({m.view, m.proj, o.width * ssaa, o.height * ssaa});
  }
  return views;
}

std::vector<int> imageLevels(const Scene& scene, const Options& o) {
  const std::vector<LevelView> views = levelViews(scene, o);
  if (views.empty()) return {};
  return finestUsefulLevels(scene, views);
}

}  // namespace gp
