#include <dlfcn.h>

#include <cstdlib>
#include <vector>

// glad first: it must be the one to define the GL types, and osmesa.h's own GL/gl.h
// include is then skipped by its guard.
#include "gl/gl.h"

#include <GL/osmesa.h>

#include "headless_context.h"

namespace gp {

std::string HeadlessContext::description() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return backend() + ": " + (r ? r : "?") + ", OpenGL " + (v ? v : "?");
}

struct OsmesaContext::Impl {
  void* lib = nullptr;
  OSMesaContext ctx = nullptr;
  decltype(&OSMesaCreateContextAttribs) create_attribs = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc = nullptr;
  decltype(&OSMesaDestroyContext) destroy = nullptr;
  std::vector<unsigned char> buffer;  // the context's own 1x1 surface; drawing goes to FBOs
};

OsmesaContext::OsmesaContext()
    : impl_(std::make_unique<Impl>()) {}

OsmesaContext::~OsmesaContext() {
  if (impl_->ctx) impl_->destroy(impl_->ctx);
  // The library stays loaded: llvmpipe's threads may outlive the context.
}

namespace {
GLADapiproc osmesaProc(void* user, const char* name) {
  auto get = reinterpret_cast<decltype(&OSMesaGetProcAddress)>(user);
  return reinterpret_cast<GLADapiproc>(get(name));
}
}  // namespace

bool OsmesaContext::create(std::string* err) {
  // GP_OSMESA_LIBRARY points at another build of the library (or, in tests, at none).
  if (const char* path = std::getenv("GP_OSMESA_LIBRARY")) {
    impl_->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  } else {
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"})
      if ((impl_->lib = dlopen(name, RTLD_NOW | RTLD_LOCAL))) break;
  }
  if (!impl_->lib) {
    *err = "OSMesa: libOSMesa is not installed (Debian: libosmesa6)";
    return false;
  }
  auto sym = [&](const char* n) { return dlsym(impl_->lib, n); };
  impl_->create_attribs = reinterpret_cast<decltype(impl_->create_attribs)>(sym("OSMesaCreateContextAttribs"));
  impl_->make_current = reinterpret_cast<decltype(impl_->make_current)>(sym("OSMesaMakeCurrent"));
  impl_->get_proc = reinterpret_cast<decltype(impl_->get_proc)>(sym("OSMesaGetProcAddress"));
  impl_->destroy = reinterpret_cast<decltype(impl_->destroy)>(sym("OSMesaDestroyContext"));
  if (!impl_->create_attribs || !impl_->make_current || !impl_->get_proc || !impl_->destroy) {
    *err = "OSMesa: the library lacks OSMesaCreateContextAttribs";
    return false;
  }
  static const int kVersions[2][2] = {{4, 5}, {3, 3}};
  for (const auto& version : kVersions) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, version[0],
                           OSMESA_CONTEXT_MINOR_VERSION, version[1], 0};
    impl_->ctx = impl_->create_attribs(attribs, nullptr);
    if (impl_->ctx) break;
  }
  if (!impl_->ctx) {
    *err = "OSMesa: cannot create an OpenGL 3.3 core context";
    return false;
  }
  impl_->buffer.assign(4, 0);
  if (!impl_->make_current(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    *err = "OSMesa: cannot make the context current";
    return false;
  }
  if (!gladLoadGLUserPtr(osmesaProc, reinterpret_cast<void*>(impl_->get_proc))) {
    *err = "OSMesa: cannot load the OpenGL functions";
    return false;
  }
  return true;
}

std::unique_ptr<HeadlessContext> createHeadlessContext(const std::string& backend, std::string* err) {
  std::string osmesa_err, egl_err;
  if (backend == "osmesa" || backend == "auto") {
    auto c = std::make_unique<OsmesaContext>();
    if (c->create(&osmesa_err)) return c;
    if (backend == "osmesa") {
      *err = osmesa_err;
      return nullptr;
    }
  }
  auto c = std::make_unique<EglContext>();
  if (c->create(&egl_err)) return c;
  *err = backend == "auto" ? osmesa_err + "; " + egl_err : egl_err;
  return nullptr;
}

}  // namespace gp
