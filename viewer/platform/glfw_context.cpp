#include "glfw_context.h"

// glad before GLFW, and GLFW told not to include a GL header of its own.
#include "gl/gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#if defined(GP_SANITIZE_BUILD)
#include <dlfcn.h>
#include <link.h>

#include <vector>
#endif

namespace gp {

namespace {
#if defined(GP_SANITIZE_BUILD)
// LeakSanitizer symbolises leak stacks at exit. glfwTerminate closes the display and unloads
// libGL, which unloads Mesa's GLX driver (swrast_dri.so): what the driver kept would then show
// as "<unknown module>", which no suppression by library can name. A sanitizer build keeps
// every object loaded so far mapped (RTLD_NODELETE) before GLFW lets go of it; a normal build
// does not need this and leaves it out.
void keepLoadedObjectsMapped() {
  std::vector<std::string> names;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* out) {
        if (info->dlpi_name && info->dlpi_name[0])
          static_cast<std::vector<std::string>*>(out)->emplace_back(info->dlpi_name);
        return 0;
      },
      &names);
  // dlopen outside the iteration: dl_iterate_phdr holds the loader's lock.
  for (const std::string& name : names) dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}
#endif

std::string g_last_error;  // GLFW reports errors through a callback, not return values
void onGlfwError(int code, const char* description) {
  g_last_error = std::string(description ? description : "unknown error") + " (GLFW error " +
                 std::to_string(code) + ")";
}
}  // namespace

GlfwWindow::~GlfwWindow() {
  if (window_) glfwDestroyWindow(window_);
#if defined(GP_SANITIZE_BUILD)
  keepLoadedObjectsMapped();
#endif
  if (initialised_) glfwTerminate();
}

bool GlfwWindow::create(int width, int height, const std::string& title, std::string* err) {
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) {
    *err = "cannot initialise GLFW: " + g_last_error;
    return false;
  }
  initialised_ = true;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // The renderer draws into its own framebuffer; the window's only receives a blit, so it
  // needs no depth, stencil or samples, and no sRGB conversion (the shader encodes).
  glfwWindowHint(GLFW_DEPTH_BITS, 0);
  glfwWindowHint(GLFW_STENCIL_BITS, 0);
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    *err = "cannot open a window with an OpenGL 3.3 core context: " + g_last_error;
    return false;
  }
  glfwMakeContextCurrent(window_);
  if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress))) {
    *err = "cannot load the OpenGL functions of the window's context";
    return false;
  }
  return true;
}

void GlfwWindow::framebufferSize(int* width, int* height) const {
  glfwGetFramebufferSize(window_, width, height);
}

void GlfwWindow::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void GlfwWindow::setSwapInterval(int interval) { glfwSwapInterval(interval); }

void GlfwWindow::swapBuffers() { glfwSwapBuffers(window_); }

bool GlfwWindow::shouldClose() const { return glfwWindowShouldClose(window_); }

std::string GlfwWindow::description() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string("GLFW ") + glfwGetVersionString() + ", " + (r ? r : "?") + ", OpenGL " + (v ? v : "?");
}

}  // namespace gp
