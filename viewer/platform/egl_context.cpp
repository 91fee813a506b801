#include <dlfcn.h>

#include <cstdlib>
#include <cstring>

#include "gl/gl.h"

// No X11 types in the EGL headers: this context never talks to a display server.
#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "headless_context.h"

namespace gp {

struct EglContext::Impl {
  void* lib = nullptr;
  PFNEGLGETPROCADDRESSPROC get_proc = nullptr;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string platform;
  PFNEGLTERMINATEPROC terminate = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy = nullptr;
};

EglContext::EglContext()
    : impl_(std::make_unique<Impl>()) {}

EglContext::~EglContext() {
  if (impl_->context != EGL_NO_CONTEXT) impl_->destroy(impl_->display, impl_->context);
  if (impl_->display != EGL_NO_DISPLAY) impl_->terminate(impl_->display);
}

std::string EglContext::platform() const { return impl_->platform; }

namespace {
GLADapiproc eglProc(void* user, const char* name) {
  return reinterpret_cast<GLADapiproc>(reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(user)(name));
}
bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}
}  // namespace

bool EglContext::create(std::string* err) {
  // GP_EGL_LIBRARY points at another libEGL (or, in tests, at none).
  const char* path = std::getenv("GP_EGL_LIBRARY");
  impl_->lib = dlopen(path ? path : "libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
  if (!impl_->lib) {
    *err = "EGL: libEGL.so.1 is not installed (Debian: libegl1)";
    return false;
  }
  impl_->get_proc = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(impl_->lib, "eglGetProcAddress"));
  if (!impl_->get_proc) {
    *err = "EGL: eglGetProcAddress missing";
    return false;
  }
  auto proc = [&](const char* n) { return impl_->get_proc(n); };
#define GP_EGL(type, name) auto name = reinterpret_cast<type>(proc(#name))
  GP_EGL(PFNEGLQUERYSTRINGPROC, eglQueryString);
  GP_EGL(PFNEGLGETPLATFORMDISPLAYEXTPROC, eglGetPlatformDisplayEXT);
  GP_EGL(PFNEGLQUERYDEVICESEXTPROC, eglQueryDevicesEXT);
  GP_EGL(PFNEGLQUERYDEVICESTRINGEXTPROC, eglQueryDeviceStringEXT);
  GP_EGL(PFNEGLINITIALIZEPROC, eglInitialize);
  GP_EGL(PFNEGLBINDAPIPROC, eglBindAPI);
  GP_EGL(PFNEGLCREATECONTEXTPROC, eglCreateContext);
  GP_EGL(PFNEGLMAKECURRENTPROC, eglMakeCurrent);
  GP_EGL(PFNEGLGETERRORPROC, eglGetError);
#undef GP_EGL
  impl_->terminate = reinterpret_cast<PFNEGLTERMINATEPROC>(proc("eglTerminate"));
  impl_->destroy = reinterpret_cast<PFNEGLDESTROYCONTEXTPROC>(proc("eglDestroyContext"));
  if (!eglQueryString || !eglGetPlatformDisplayEXT || !eglInitialize || !eglCreateContext || !eglMakeCurrent) {
    *err = "EGL: the library lacks EGL_EXT_platform_base";
    return false;
  }
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  // The device platform first, preferring a hardware device over Mesa's software one (an
  // NVIDIA GPU where there is one); else the surfaceless platform.
  if (eglQueryDevicesEXT && hasExtension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (eglQueryDevicesEXT(16, devices, &count) && count > 0) {
      int pick = 0;
      for (int i = 0; i < count; ++i) {
        const char* ext = eglQueryDeviceStringEXT ? eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS) : nullptr;
        if (!hasExtension(ext, "EGL_MESA_device_software")) {
          pick = i;
          break;
        }
      }
      EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[pick], nullptr);
      EGLint major = 0, minor = 0;
      if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
        impl_->display = d;
        impl_->platform = "device " + std::to_string(pick);
      }
    }
  }
  if (impl_->display == EGL_NO_DISPLAY && hasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
      impl_->display = d;
      impl_->platform = "surfaceless";
    }
  }
  if (impl_->display == EGL_NO_DISPLAY) {
    *err = "EGL: neither the device nor the surfaceless platform gives a display";
    return false;
  }
  const char* dext = eglQueryString(impl_->display, EGL_EXTENSIONS);
  if (!hasExtension(dext, "EGL_KHR_surfaceless_context") || !hasExtension(dext, "EGL_KHR_no_config_context")) {
    *err = "EGL: the display lacks surfaceless, configless contexts";
    return false;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *err = "EGL: no desktop OpenGL API";
    return false;
  }
  static const int kVersions[2][2] = {{4, 5}, {3, 3}};
  for (const auto& v : kVersions) {
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, v[0], EGL_CONTEXT_MINOR_VERSION, v[1],
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    impl_->context = eglCreateContext(impl_->display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (impl_->context != EGL_NO_CONTEXT) break;
  }
  if (impl_->context == EGL_NO_CONTEXT) {
    *err = "EGL: cannot create an OpenGL 3.3 core context (error " + std::to_string(eglGetError()) + ")";
    return false;
  }
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context)) {
    *err = "EGL: cannot make the context current";
    return false;
  }
  if (!gladLoadGLUserPtr(eglProc, reinterpret_cast<void*>(impl_->get_proc))) {
    *err = "EGL: cannot load the OpenGL functions";
    return false;
  }
  return true;
}

}  // namespace gp
