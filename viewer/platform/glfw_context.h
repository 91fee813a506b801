// A window with an OpenGL 3.3 core context from GLFW. The renderer never sees this: the
// window app hands it a framebuffer id and a size. GLFW stays behind this interface: the
// window app registers a WindowListener and never sees a GLFWwindow* or a GLFW code.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gp {

// Key codes as the listener gets them: digits and letters are their ASCII codes (letters in
// upper case, whatever the keyboard's case), Escape is kKeyEscape; other keys are not passed.
constexpr int kKeyEscape = 27;

// Mouse buttons by number: 0 the left (primary) one, 1 the right, 2 the middle, 3.. the others.
constexpr int kMouseLeft = 0;

// What the window tells its owner. Each handler is optional; all are called from
// pollEvents() / waitEvents(), on the thread that calls them. Cursor positions are in window
// coordinates (screen coordinates, not framebuffer pixels), as the events carry them.
struct WindowListener {
  std::function<void(int key)> key_pressed;
  std::function<void(int button, bool pressed)> mouse_button;
  std::function<void(double x, double y)> cursor_moved;
  std::function<void(double yoffset)> scrolled;
  std::function<void(const std::vector<std::string>& paths)> dropped;
};

class GlfwWindow {
 public:
  GlfwWindow();
  ~GlfwWindow();
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  // Initialises GLFW, opens a window of width x height screen coordinates with an OpenGL 3.3
  // core (forward-compatible) context, makes it current and loads the GL functions. False +
  // `err` when there is no display or no such context.
  bool create(int width, int height, const std::string& title, std::string* err);

  // Replaces the handlers the events go to (none before this is called).
  void setListener(WindowListener listener);
  // Handles the pending events and returns.
  void pollEvents();
  // Waits for an event for at most `timeout_s` seconds, then handles what came.
  void waitEvents(double timeout_s);

  // The window's size in screen coordinates, and a request for another (applied by the
  // window system some events later).
  void windowSize(int* width, int* height) const;
  void setWindowSize(int width, int height);
  // The drawable size in pixels (differs from the window size on HiDPI screens).
  void framebufferSize(int* width, int* height) const;
  // Where the pointer is now, in window coordinates (the window system's answer, not the
  // last cursor event's).
  void cursorPosition(double* x, double* y) const;
  void setTitle(const std::string& title);
  // 0 = present without waiting for vertical sync, 1 = wait for it. Needs the context current.
  void setSwapInterval(int interval);
  void swapBuffers();
  bool shouldClose() const;
  void requestClose();  // shouldClose() is true from now on
  std::string description() const;  // renderer and version strings; needs the context current

  struct Impl;  // the GLFW state, only glfw_context.cpp knows it

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace gp
