// Internal to loader/: opens one of the tool's decoder modules (a shared object built beside
// the executable: gltf-preview-oiio.so, gltf-preview-draco.so, gltf-preview-webp.so) the
// first time a file needs it, so that a render that does not use a decoder never maps its
// library (docs/limits.md).
#pragma once

#include <string>

namespace gp::detail {

// dlopen()s `file` from, in order: the environment variable `env_var` (a full path), the
// executable's folder, ../lib/gltf-preview/ from it, and the build tree's viewer folder.
// Returns the entry `symbol` (a function taking nothing) or nullptr with `failure` set.
void* openModuleEntry(const char* file, const char* env_var, const char* symbol, std::string* failure);

}  // namespace gp::detail
