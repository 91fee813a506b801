#include "window/view_document.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "extension.h"
#include "scene_files.h"

namespace fs = std::filesystem;

namespace gp {

namespace {

bool isSceneFile(const fs::path& p) {
  const std::string ext = lowerExtension(p);
  return ext == ".gltf" || ext == ".glb";
}

}  // namespace

DropAction classifyDrop(const std::vector<std::string>& paths) {
  DropAction a;
  std::error_code ec;
  for (const auto& p : paths)
    if (isSceneFile(p) && fs::is_regular_file(p, ec)) {
      a.kind = DropKind::Scene;
      a.path = p;
      break;
    }
  if (a.kind == DropKind::Rejected)
    for (const auto& p : paths)
      if (fs::is_directory(p, ec)) {
        a.kind = DropKind::Environment;
        a.path = p;
        break;
      }
  if (a.kind == DropKind::Rejected) {
    a.message = paths.empty() ? "nothing was dropped" : "dropped " + paths.front();
    if (paths.size() > 1) a.message += " and " + std::to_string(paths.size() - 1) + " more";
    a.message += ": expected a .gltf or .glb file, or a folder of six cube faces (px nx py ny pz nz)";
  } else if (paths.size() > 1) {
    a.message = "used " + a.path + ", ignored " + std::to_string(paths.size() - 1) + " other dropped path(s)";
  }
  return a;
}

std::vector<std::string> sceneDependencies(const std::string& path) {
  std::vector<std::string> out{path};
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path dir = fs::path(path).parent_path();
  for (const std::string& rel : namedFiles(sceneJsonOf(bytes))) {
    const std::string file = (dir / rel).lexically_normal().string();
    if (std::find(out.begin(), out.end(), file) == out.end()) out.push_back(file);
  }
  return out;
}

void ViewDocument::prepare(const RenderSettings& settings, const PrepareOptions& options) {
  if (!current_) return;
  PrepareInfo info;
  prepareEnvironment(current_.get(), settings, options, &info);
}

bool ViewDocument::load(const std::string& path, const std::string& env) {
  if (path.empty()) {
    error_ = "no scene file";
    return false;
  }
  LoadOptions lo = base_;
  lo.env = env;
  auto scene = std::make_unique<Scene>();
  LoadError e;
  if (!loadScene(path, lo, scene.get(), &e)) {
    error_ = e.message;
    return false;
  }
  if (prefilter_ && scene->env_kind == EnvKind::Cube && scene->environment) {
    PrefilterInfo info;
    prefilterEnvironment(&*scene->environment, prefilter_options_, &info);
  } else if (prefilter_ && scene->env_kind == EnvKind::BuiltIn) {
    scene->warnings.push_back("--roughness needs a cube environment; the built-in sky stays a mirror");
  }
  previous_ = std::move(current_);
  previous_path_ = path_;
  previous_env_ = env_;
  current_ = std::move(scene);
  path_ = path;
  env_ = env;
  error_.clear();
  ++loads_;
  return true;
}

bool ViewDocument::applyDrop(const std::vector<std::string>& paths) {
  const DropAction a = classifyDrop(paths);
  switch (a.kind) {
    case DropKind::Scene:
      return load(a.path, env_);
    case DropKind::Environment:
      if (path_.empty()) {
        // No scene yet: remember the environment for the first scene that is dropped.
        env_ = a.path;
        error_ = "environment " + a.path + " set; drop a .gltf or .glb file to see it";
        return false;
      }
      return load(path_, a.path);
    case DropKind::Rejected:
      break;
  }
  error_ = a.message;
  return false;
}

void ViewDocument::revert(const std::string& why) {
  if (previous_) {
    current_ = std::move(previous_);
    path_ = previous_path_;
    env_ = previous_env_;
  } else {
    current_.reset();
  }
  error_ = why;
}

std::vector<std::string> ViewDocument::watchedFiles() const {
  std::vector<std::string> files;
  if (!path_.empty()) files = sceneDependencies(path_);
  std::error_code ec;
  if (!env_.empty() && env_ != "none" && fs::is_directory(env_, ec))
    for (const auto& e : fs::directory_iterator(env_, ec)) {
      const std::string ext = lowerExtension(e.path());
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") files.push_back(e.path().string());
    }
  return files;
}

}  // namespace gp
