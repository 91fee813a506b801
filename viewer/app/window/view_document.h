// What the window shows: the scene file, its environment and the last good load. Handles
// dropped paths and lists the files to watch. CPU only: no GL, no GLFW, so it is tested
// without a window.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "environment/prefilter.h"
#include "loader.h"
#include "plan/environment_prep.h"

namespace gp {

enum class DropKind { Scene,
                      Environment,
                      Rejected };

struct DropAction {
  DropKind kind = DropKind::Rejected;
  std::string path;  // the scene file or the environment folder
  std::string message;  // why it was rejected, or what else was ignored
};

// Decides what dropping `paths` onto the window does: the first .gltf / .glb file (any case)
// becomes the scene; else the first folder becomes the environment (its six faces are checked
// when it loads); else the drop is rejected with a message naming what was dropped.
DropAction classifyDrop(const std::vector<std::string>& paths);

// The files that loading `path` reads: the file itself, then its external buffers and images
// (URIs resolved against its folder and percent-decoded; data: URIs skipped). A file that
// cannot be read or parsed lists only itself.
std::vector<std::string> sceneDependencies(const std::string& path);

class ViewDocument {
 public:
  // `base` carries the options every load uses (scene index, which images to decode).
  explicit ViewDocument(const LoadOptions& base)
      : base_(base) {}

  // --roughness: every later load prefilters its cube environment with `options` (the light's
  // own mips, the cache, or a GGX prefilter computed here), as `render --roughness` does.
  void prefilterWith(const PrefilterOptions& options) {
    prefilter_ = true;
    prefilter_options_ = options;
  }

  // The environment data the current scene's variants read under `settings` (the plan's
  // environmentNeeds: prefiltered levels, irradiance coefficients, the BRDF table), prepared as
  // `render` does (prepareEnvironment); a no-op for what is already there.
  void prepare(const RenderSettings& settings, const PrepareOptions& options);

  // Loads `path` with environment `env` ("" = the file's own, "none", or a folder). On success
  // the new scene replaces the current one (which is kept as previous()) and error() is cleared;
  // on failure the current scene stays and error() holds the loader's sentence.
  bool load(const std::string& path, const std::string& env);
  bool reload() { return load(path_, env_); }

  // Applies a drop: a scene file loads with the current environment; a folder reloads the
  // current scene with it as the environment. False when nothing changed (error() says why).
  bool applyDrop(const std::vector<std::string>& paths);

  // Puts the previous scene back after the renderer could not take the new one, with `why`
  // as the error.
  void revert(const std::string& why);
  void dropPrevious() { previous_.reset(); }

  bool hasScene() const { return current_ != nullptr; }
  const Scene& scene() const { return *current_; }  // needs hasScene(); the address is stable until the next load
  const std::string& path() const { return path_; }
  const std::string& env() const { return env_; }
  const std::string& error() const { return error_; }
  int loads() const { return loads_; }  // successful loads so far

  // The files whose change should reload the scene: sceneDependencies(path()) and the image
  // files of a folder environment.
  std::vector<std::string> watchedFiles() const;

 private:
  LoadOptions base_;
  bool prefilter_ = false;
  PrefilterOptions prefilter_options_;
  std::unique_ptr<Scene> current_, previous_;
  std::string path_, env_, previous_path_, previous_env_, error_;
  int loads_ = 0;
};

}  // namespace gp
