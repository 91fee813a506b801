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

struct GlfwWindow::Impl {
  GLFWwindow* window = nullptr;
  bool initialised = false;
  WindowListener listener;
};

namespace {
GlfwWindow::Impl* implOf(GLFWwindow* w) { return static_cast<GlfwWindow::Impl*>(glfwGetWindowUserPointer(w)); }

// GLFW's codes for digits and letters are their ASCII (upper case) codes.
int keyCode(int glfw_key) {
  if ((glfw_key >= GLFW_KEY_0 && glfw_key <= GLFW_KEY_9) || (glfw_key >= GLFW_KEY_A && glfw_key <= GLFW_KEY_Z))
    return glfw_key;
  if (glfw_key == GLFW_KEY_ESCAPE) return kKeyEscape;
  return -1;
}
}  // namespace

GlfwWindow::GlfwWindow()
    : impl_(std::make_unique<Impl>()) {}

GlfwWindow::~GlfwWindow() {
  if (impl_->window) glfwDestroyWindow(impl_->window);
#if defined(GP_SANITIZE_BUILD)
  keepLoadedObjectsMapped();
#endif
  if (impl_->initialised) glfwTerminate();
}

bool GlfwWindow::create(int width, int height, const std::string& title, std::string* err) {
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) {
    *err = "cannot initialise GLFW: " + g_last_error;
    return false;
  }
  impl_->initialised = true;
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
  GLFWwindow* win = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!win) {
    *err = "cannot open a window with an OpenGL 3.3 core context: " + g_last_error;
    return false;
  }
  impl_->window = win;
  glfwMakeContextCurrent(win);
  if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress))) {
    *err = "cannot load the OpenGL functions of the window's context";
    return false;
  }
  // The events go to the listener of the moment; the callbacks are installed once.
  glfwSetWindowUserPointer(win, impl_.get());
  glfwSetKeyCallback(win, [](GLFWwindow* w, int key, int, int action, int) {
    const WindowListener& l = implOf(w)->listener;
    if (action != GLFW_PRESS || !l.key_pressed) return;
    if (const int k = keyCode(key); k >= 0) l.key_pressed(k);
  });
  glfwSetMouseButtonCallback(win, [](GLFWwindow* w, int button, int action, int) {
    const WindowListener& l = implOf(w)->listener;
    // GLFW numbers the buttons as kMouseLeft and the rest of the header do.
    if ((action == GLFW_PRESS || action == GLFW_RELEASE) && l.mouse_button) l.mouse_button(button, action == GLFW_PRESS);
  });
  glfwSetCursorPosCallback(win, [](GLFWwindow* w, double x, double y) {
    const WindowListener& l = implOf(w)->listener;
    if (l.cursor_moved) l.cursor_moved(x, y);
  });
  glfwSetScrollCallback(win, [](GLFWwindow* w, double, double yoffset) {
    const WindowListener& l = implOf(w)->listener;
    if (l.scrolled) l.scrolled(yoffset);
  });
  glfwSetDropCallback(win, [](GLFWwindow* w, int count, const char** paths) {
    const WindowListener& l = implOf(w)->listener;
    if (l.dropped) l.dropped(std::vector<std::string>(paths, paths + count));
  });
  return true;
}

void GlfwWindow::setListener(WindowListener listener) { impl_->listener = std::move(listener); }

void GlfwWindow::pollEvents() { glfwPollEvents(); }

void GlfwWindow::waitEvents(double timeout_s) { glfwWaitEventsTimeout(timeout_s); }

void GlfwWindow::windowSize(int* width, int* height) const { glfwGetWindowSize(impl_->window, width, height); }

void GlfwWindow::setWindowSize(int width, int height) { glfwSetWindowSize(impl_->window, width, height); }

void GlfwWindow::framebufferSize(int* width, int* height) const {
  glfwGetFramebufferSize(impl_->window, width, height);
}

void GlfwWindow::cursorPosition(double* x, double* y) const { glfwGetCursorPos(impl_->window, x, y); }

void GlfwWindow::setTitle(const std::string& title) { glfwSetWindowTitle(impl_->window, title.c_str()); }

void GlfwWindow::setSwapInterval(int interval) { glfwSwapInterval(interval); }

void GlfwWindow::swapBuffers() { glfwSwapBuffers(impl_->window); }

bool GlfwWindow::shouldClose() const { return glfwWindowShouldClose(impl_->window); }

void GlfwWindow::requestClose() { glfwSetWindowShouldClose(impl_->window, GLFW_TRUE); }

std::string GlfwWindow::description() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string("GLFW ") + glfwGetVersionString() + ", " + (r ? r : "?") + ", OpenGL " + (v ? v : "?");
}

}  // namespace gp
