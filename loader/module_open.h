// Internal to loader/: opens one of the tool's decoder modules (a shared object built beside
// the executable: gltf-preview-oiio.so, gltf-preview-draco.so, gltf-preview-webp.so) the
// first time a file needs it, so that a render that does not use a decoder never maps its
// library (docs/limits.md).
#pragma once

#include <string>
#include <vector>

namespace gp::detail {

// Where a module `file` is looked for, in order: the environment variable `env_var` (a full
// path), the executable's folder, ../lib/gltf-preview/ from it, and the build tree's viewer
// folder.
std::vector<std::string> moduleCandidates(const char* file, const char* env_var);

// dlopen()s `file` from moduleCandidates() in turn. Returns the entry `symbol` (a function
// taking nothing) of the first candidate whose entry `accept` takes, or nullptr with
// `failure` set (the last candidate's reason).
void* openModuleEntry(const char* file, const char* env_var, const char* symbol, bool (*accept)(void* entry),
                      std::string* failure);

// What names a module: its file, the environment variable that overrides its path, its entry
// symbol, the library's name for messages and the interface version the entry must report.
struct ModuleId {
  const char* file;
  const char* env_var;
  const char* symbol;
  const char* name;
  int version;
};

// The interface of one module, opened once per process (the first call; thread-safe): the
// entry `Api::module.symbol` returns a `const Api*` whose `version` must be
// `Api::module.version`, checked per candidate. nullptr + `err` ("cannot load the <name>
// module (why)") when none fits.
template <class Api>
const Api* moduleApi(std::string* err) {
  struct Opened {
    const Api* api = nullptr;
    std::string failure;
  };
  using Entry = const Api* (*)();
  static const Opened opened = [] {
    Opened o;
    const auto accept = [](void* entry) { return reinterpret_cast<Entry>(entry)()->version == Api::module.version; };
    if (void* entry = openModuleEntry(Api::module.file, Api::module.env_var, Api::module.symbol, accept, &o.failure))
      o.api = reinterpret_cast<Entry>(entry)();
    return o;
  }();
  if (!opened.api && err) *err = std::string("cannot load the ") + Api::module.name + " module (" + opened.failure + ")";
  return opened.api;
}

}  // namespace gp::detail
