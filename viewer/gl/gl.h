// The project's one include of the generated OpenGL loader.
#pragma once
#ifdef GP_NO_GL_HEADERS
#error "a CPU-only file includes the OpenGL header: only viewer/render, viewer/platform and the GL tests compile GL (docs/architecture.md)"
#endif
#include <glad/gl.h>
