// The paper's ConfigReader: a small `key = value` file for resolution, key bindings, the
// screenshot path and raio render's look options (background, environment, ambient, exposure,
// tonemap: apps/common/look_options.h, the command line's names without the dashes, '_' or '-'),
// read with CLI11's config reader (comments after '#', quotes removed).
// Every setting has a default, so no file is needed; a bad line is an error naming file:line,
// never silently ignored.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "look_options.h"

namespace raio::view {

// What a key does in the window.
enum class Action {
  quit, reset_camera, switch_backend, screenshot, depth_up, depth_down,
  fly_forward, fly_back, fly_left, fly_right, fly_up, fly_down,
  test_fill_x, test_fill_y, test_ray_direction, scene_f8, scene_f9,
};

struct ViewConfig {
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  std::uint32_t spp = 64;  // accumulation stops here until something changes
  std::string screenshot = "raio-view-{n}.png";  // {n}: 1, 2, ... per P press
  float fly_speed = 0.5f;  // scene radii per second
  std::map<int, Action> keys;  // GLFW key code -> action
  app::LookOptions look;  // each checked as the command line's option is; the command line wins
};

// Defaults, bindings included (Esc, R, Tab, P, +/-, WASD + Q/E, F5..F9).
ViewConfig default_config();

// Applies the file's lines over `base`. Throws raio::Error(where = "FILE:LINE") for a line
// without '=', an unknown setting, a bad number, an unknown key name, or a look value the
// command line would refuse (the message then is the option's: "--tonemap: unknown ...").
ViewConfig read_config(const std::string& path, ViewConfig base);
// The same over text already in memory (`name` stands in for the file name in errors).
ViewConfig parse_config(const std::string& text, const std::string& name, ViewConfig base);

// "ESCAPE" -> GLFW_KEY_ESCAPE etc.; -1 when unknown.
int key_code(const std::string& name);
const char* action_name(Action a);

}  // namespace raio::view
