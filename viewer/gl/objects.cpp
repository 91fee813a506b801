#include "objects.h"

#include "gl.h"

namespace gp::gl {

void deleteBuffer(unsigned id) { glDeleteBuffers(1, &id); }
void deleteVertexArray(unsigned id) { glDeleteVertexArrays(1, &id); }
void deleteTexture(unsigned id) { glDeleteTextures(1, &id); }
void deleteFramebuffer(unsigned id) { glDeleteFramebuffers(1, &id); }
void deleteRenderbuffer(unsigned id) { glDeleteRenderbuffers(1, &id); }
void deleteProgram(unsigned id) { glDeleteProgram(id); }

namespace {
// A new name from one of the glGen* functions (each takes a count and an array of names).
template <class N>
N made(void (*gen)(GLsizei, GLuint*)) {
  GLuint id = 0;
  gen(1, &id);
  return N(id);
}
}  // namespace

Buffer makeBuffer() { return made<Buffer>(glGenBuffers); }
VertexArray makeVertexArray() { return made<VertexArray>(glGenVertexArrays); }
Texture makeTexture() { return made<Texture>(glGenTextures); }
Framebuffer makeFramebuffer() { return made<Framebuffer>(glGenFramebuffers); }
Renderbuffer makeRenderbuffer() { return made<Renderbuffer>(glGenRenderbuffers); }

}  // namespace gp::gl
