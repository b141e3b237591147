// The GLFW window (no client API: Vulkan presents into it) and the input gathered from its
// callbacks between two frames. Owns glfwInit/glfwTerminate.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

struct GLFWwindow;

namespace raio::view {

// True when an X11 or Wayland display is named in the environment. Checked before GLFW or
// Vulkan are touched, so a headless machine gets one clear line instead of a library's error.
bool display_available();

struct Input {
  std::vector<int> pressed;  // GLFW key codes pressed since the last take_input()
  double orbit_dx = 0, orbit_dy = 0;  // left drag, pixels
  double pan_dx = 0, pan_dy = 0;      // right or middle drag, pixels
  double scroll = 0;                  // wheel steps
};

class Window {
 public:
  Window(std::uint32_t width, std::uint32_t height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* get() const { return window_; }
  bool should_close() const;
  void close();
  void set_title(const std::string& title);
  bool key_down(int key) const;
  // wait: block until an event arrives (at most `wait_s`) instead of polling.
  void process_events(bool wait, double wait_s);
  Input take_input();

 private:
  static void on_key(GLFWwindow* w, int key, int scancode, int action, int mods);
  static void on_cursor(GLFWwindow* w, double x, double y);
  static void on_scroll(GLFWwindow* w, double dx, double dy);
  GLFWwindow* window_ = nullptr;
  Input input_;
  double last_x_ = 0, last_y_ = 0;
  bool have_cursor_ = false;
};

}  // namespace raio::view
