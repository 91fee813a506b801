#include "osmesa_context.h"

#include <vector>

// glad first: it must be the one to define the GL types, and osmesa.h's own GL/gl.h
// include is then skipped by its guard.
#include "gl/gl.h"

#include <GL/osmesa.h>

namespace gp {

struct OsmesaContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // the context's own 1x1 surface; drawing goes to FBOs
};

OsmesaContext::OsmesaContext() : impl_(std::make_unique<Impl>()) {}

OsmesaContext::~OsmesaContext() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

bool OsmesaContext::create(std::string* err) {
  static const int kVersions[2][2] = {{4, 5}, {3, 3}};
  for (const auto& version : kVersions) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, version[0],
                           OSMESA_CONTEXT_MINOR_VERSION, version[1], 0};
    impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (impl_->ctx) break;
  }
  if (!impl_->ctx) {
    *err = "OSMesa: cannot create an OpenGL 3.3 core context";
    return false;
  }
  impl_->buffer.assign(4, 0);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    *err = "OSMesa: cannot make the context current";
    return false;
  }
  if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(OSMesaGetProcAddress))) {
    *err = "OSMesa: cannot load the OpenGL functions";
    return false;
  }
  return true;
}

std::string OsmesaContext::description() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string("OSMesa ") + (r ? r : "?") + ", OpenGL " + (v ? v : "?");
}

}  // namespace gp
