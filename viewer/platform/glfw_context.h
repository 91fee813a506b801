// A window with an OpenGL 3.3 core context from GLFW. The renderer never sees this: the
// window app hands it a framebuffer id and a size.
#pragma once

#include <string>

struct GLFWwindow;

namespace gp {

class GlfwWindow {
 public:
  GlfwWindow() = default;
  ~GlfwWindow();
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  // Initialises GLFW, opens a window of width x height screen coordinates with an OpenGL 3.3
  // core (forward-compatible) context, makes it current and loads the GL functions. False +
  // `err` when there is no display or no such context.
  bool create(int width, int height, const std::string& title, std::string* err);

  GLFWwindow* handle() const { return window_; }
  // The drawable size in pixels (differs from the window size on HiDPI screens).
  void framebufferSize(int* width, int* height) const;
  void setTitle(const std::string& title);
  // 0 = present without waiting for vertical sync, 1 = wait for it. Needs the context current.
  void setSwapInterval(int interval);
  void swapBuffers();
  bool shouldClose() const;
  std::string description() const;  // renderer and version strings; needs the context current

 private:
  GLFWwindow* window_ = nullptr;
  bool initialised_ = false;
};

}  // namespace gp
