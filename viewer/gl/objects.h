// Move-only RAII wrappers for GL object names. Constructing an empty wrapper needs no
// context; creating and destroying a name needs a current context. No GL header: a class
// that owns GL objects can be declared where GL is not compiled (the names are GLuint, an
// unsigned int; objects.cpp makes and deletes them).
#pragma once

#include <utility>

namespace gp::gl {

template <void (*Delete)(unsigned)>
class Name {
 public:
  Name() = default;
  explicit Name(unsigned id)
      : id_(id) {}
  Name(Name&& o) noexcept
      : id_(std::exchange(o.id_, 0)) {}
  Name& operator=(Name&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Name(const Name&) = delete;
  Name& operator=(const Name&) = delete;
  ~Name() { reset(); }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }
  unsigned id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }

 private:
  unsigned id_ = 0;
};

void deleteBuffer(unsigned id);
void deleteVertexArray(unsigned id);
void deleteTexture(unsigned id);
void deleteFramebuffer(unsigned id);
void deleteRenderbuffer(unsigned id);
void deleteProgram(unsigned id);

using Buffer = Name<deleteBuffer>;
using VertexArray = Name<deleteVertexArray>;
using Texture = Name<deleteTexture>;
using Framebuffer = Name<deleteFramebuffer>;
using Renderbuffer = Name<deleteRenderbuffer>;
using Program = Name<deleteProgram>;

Buffer makeBuffer();
VertexArray makeVertexArray();
Texture makeTexture();
Framebuffer makeFramebuffer();
Renderbuffer makeRenderbuffer();

}  // namespace gp::gl
