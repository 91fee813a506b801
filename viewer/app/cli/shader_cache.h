// Mesa's on-disk shader cache where the tool runs (docs/performance.md). llvmpipe compiles
// each shader variant with LLVM; a warm cache turns that into a file read. Mesa disables
// its cache (with a line on stderr) when the folder it picks cannot be written, as for a
// thumbnailer run with HOME on a read-only or missing folder.
#pragma once

#include <string>

namespace gp {

// The folder Mesa caches shaders in: MESA_SHADER_CACHE_DIR when it is set; else the first
// that exists or can be created, and is writable, of Mesa's own default
// ($XDG_CACHE_HOME/mesa_shader_cache, else $HOME/.cache/mesa_shader_cache), the project's
// cache (defaultCacheDir()/mesa_shader_cache), $XDG_RUNTIME_DIR/gltf-preview/mesa_shader_cache
// and $TMPDIR (else /var/tmp)/gltf-preview-UID/mesa_shader_cache (made 0700, used only when
// it is this user's own folder and no link). "" when none is.
std::string chooseShaderCacheDir();

// Sets MESA_SHADER_CACHE_DIR to chooseShaderCacheDir() before any GL context exists, so
// that Mesa and the sandbox (which lets a worker write that folder) use the same one.
// Returns the folder, "" when none could be used (the environment is left as it was).
std::string prepareShaderCache();

}  // namespace gp
