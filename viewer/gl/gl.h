// The project's one include of the generated OpenGL loader.
#pragma once
#include <glad/gl.h>
