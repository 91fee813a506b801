// GLSL sources of shaders/, embedded at build time.
#pragma once
namespace gp::shaders {
extern const char* const k_preview_vert;
extern const char* const k_preview_frag;
}  // namespace gp::shaders
