#include "window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>

#include "engine/error.h"

namespace raio::view {
namespace {
std::string g_glfw_error;  // GLFW reports through a callback; kept for the exception text
void on_error(int, const char* text) { g_glfw_error = text ? text : "unknown GLFW error"; }

bool set(const char* name) {
  const char* v = std::getenv(name);
  return v && *v;
}
}  // namespace

bool display_available() { return set("DISPLAY") || set("WAYLAND_DISPLAY"); }

Window::Window(std::uint32_t width, std::uint32_t height, const std::string& title) {
  glfwSetErrorCallback(on_error);
  if (!glfwInit()) throw Error("window", "cannot open the display: " + g_glfw_error);
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    throw Error("window", "GLFW found no Vulkan loader or no surface support: " + g_glfw_error);
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  // The render resolution is fixed for a session (accumulation, the config file); a resized
  // window would only stretch or crop it.
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  window_ = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw Error("window", "cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                                 " window: " + g_glfw_error);
  }
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, on_key);
  glfwSetCursorPosCallback(window_, on_cursor);
  glfwSetScrollCallback(window_, on_scroll);
}

Window::~Window() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }
void Window::close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }
bool Window::key_down(int key) const { return glfwGetKey(window_, key) == GLFW_PRESS; }

void Window::process_events(bool wait, double wait_s) {
  if (wait)
    glfwWaitEventsTimeout(wait_s);
  else
    glfwPollEvents();
}

Input Window::take_input() {
  Input out = std::move(input_);
  input_ = {};
  return out;
}

void Window::on_key(GLFWwindow* w, int key, int, int action, int) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(w));
  if (action == GLFW_PRESS && key != GLFW_KEY_UNKNOWN) self->input_.pressed.push_back(key);
}

void Window::on_cursor(GLFWwindow* w, double x, double y) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(w));
  if (self->have_cursor_) {
    const double dx = x - self->last_x_, dy = y - self->last_y_;
    if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
      self->input_.orbit_dx += dx;
      self->input_.orbit_dy += dy;
    } else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
               glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS) {
      self->input_.pan_dx += dx;
      self->input_.pan_dy += dy;
    }
  }
  self->last_x_ = x;
  self->last_y_ = y;
  self->have_cursor_ = true;
}

void Window::on_scroll(GLFWwindow* w, double, double dy) {
  static_cast<Window*>(glfwGetWindowUserPointer(w))->input_.scroll += dy;
}

}  // namespace raio::view
