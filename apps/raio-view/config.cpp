#include "config.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>

#include "engine/error.h"
#include "engine/render_settings.h"

namespace raio::view {
namespace {

struct ActionName {
  Action action;
  const char* name;
};
constexpr ActionName kActions[] = {
    {Action::quit, "quit"},
    {Action::reset_camera, "reset"},
    {Action::switch_backend, "switch_backend"},
    {Action::screenshot, "screenshot"},
    {Action::depth_up, "depth_up"},
    {Action::depth_down, "depth_down"},
    {Action::fly_forward, "forward"},
    {Action::fly_back, "back"},
    {Action::fly_left, "left"},
    {Action::fly_right, "right"},
    {Action::fly_up, "up"},
    {Action::fly_down, "down"},
    {Action::test_fill_x, "fill_x"},
    {Action::test_fill_y, "fill_y"},
    {Action::test_ray_direction, "ray_direction"},
    {Action::scene_f8, "scene_f8"},
    {Action::scene_f9, "scene_f9"},
};

struct KeyName {
  const char* name;
  int code;
};
constexpr KeyName kNamedKeys[] = {
    {"ESCAPE", GLFW_KEY_ESCAPE}, {"TAB", GLFW_KEY_TAB},         {"SPACE", GLFW_KEY_SPACE},
    {"ENTER", GLFW_KEY_ENTER},   {"BACKSPACE", GLFW_KEY_BACKSPACE}, {"MINUS", GLFW_KEY_MINUS},
    {"EQUAL", GLFW_KEY_EQUAL},   {"KP_ADD", GLFW_KEY_KP_ADD},   {"KP_SUBTRACT", GLFW_KEY_KP_SUBTRACT},
    {"UP", GLFW_KEY_UP},         {"DOWN", GLFW_KEY_DOWN},       {"LEFT", GLFW_KEY_LEFT},
    {"RIGHT", GLFW_KEY_RIGHT},   {"HOME", GLFW_KEY_HOME},       {"PAGE_UP", GLFW_KEY_PAGE_UP},
    {"PAGE_DOWN", GLFW_KEY_PAGE_DOWN},
};

std::string trim(const std::string& s) { return CLI::detail::trim_copy(s); }

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::toupper(c)); });
  return s;
}

std::uint32_t parse_uint(const std::string& v, const std::string& where, std::uint32_t lo, std::uint32_t hi) {
  std::uint32_t x = 0;
  auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || end != v.data() + v.size() || x < lo || x > hi)
    throw Error(where, "'" + v + "' is not a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
  return x;
}

float parse_float(const std::string& v, const std::string& where) {
  float x = 0.0f;
  auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || end != v.data() + v.size() || !(x > 0.0f) || x > 1e6f)
    throw Error(where, "'" + v + "' is not a positive number");
  return x;
}

// The look options by their config names (the flags without "--", '-' or '_' between words).
std::optional<std::string>* look_text(app::LookOptions& o, const std::string& key) {
  if (key == "ambient") return &o.ambient;
  if (key == "background") return &o.background;
  if (key == "environment") return &o.environment;
  if (key == "tonemap") return &o.tonemap;
  return nullptr;
}

std::optional<float>* look_number(app::LookOptions& o, const std::string& key) {
  if (key == "environment_rotation" || key == "environment-rotation") return &o.environment_rotation;
  if (key == "environment_scale" || key == "environment-scale") return &o.environment_scale;
  if (key == "exposure") return &o.exposure;
  return nullptr;
}

// value for `key` into look, refused as the command line refuses it, named by file:line.
void set_look(app::LookOptions& look, const std::string& key, const std::string& value, const std::string& where) {
  app::LookOptions one;
  if (auto* text = look_text(one, key)) {
    *text = value;
  } else {
    float x = 0.0f;
    auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), x);
    if (ec != std::errc() || end != value.data() + value.size()) throw Error(where, "'" + value + "' is not a number");
    *look_number(one, key) = x;
  }
  // The file need not exist yet, nor 'env' have its environment: the command line may give
  // them; the merged options are checked again before the window opens.
  if (key != "environment" && value != "env") {
    try {
      RenderSettings s;
      apply_look_options(one, s);
      validate(s);
    } catch (const Error& e) {
      throw Error(where, e.what());
    }
  }
  look = one.over(look);
}

std::string known_settings() {
  std::string s = "width, height, spp, screenshot, fly_speed, ambient, background, environment, "
                  "environment_rotation, environment_scale, exposure, tonemap";
  for (const auto& a : kActions) s += std::string(", key.") + a.name;
  return s;
}

}  // namespace

const char* action_name(Action a) {
  for (const auto& x : kActions)
    if (x.action == a) return x.name;
  return "?";
}

int key_code(const std::string& raw) {
  const std::string n = upper(raw);
  if (n.size() == 1 && n[0] >= 'A' && n[0] <= 'Z') return GLFW_KEY_A + (n[0] - 'A');
  if (n.size() == 1 && n[0] >= '0' && n[0] <= '9') return GLFW_KEY_0 + (n[0] - '0');
  if (n.size() >= 2 && n[0] == 'F') {
    int f = 0;
    auto [end, ec] = std::from_chars(n.data() + 1, n.data() + n.size(), f);
    if (ec == std::errc() && end == n.data() + n.size() && f >= 1 && f <= 25) return GLFW_KEY_F1 + f - 1;
  }
  for (const auto& k : kNamedKeys)
    if (n == k.name) return k.code;
  return -1;
}

ViewConfig default_config() {
  ViewConfig c;
  const std::pair<int, Action> keys[] = {
      {GLFW_KEY_ESCAPE, Action::quit},       {GLFW_KEY_R, Action::reset_camera},
      {GLFW_KEY_TAB, Action::switch_backend}, {GLFW_KEY_P, Action::screenshot},
      {GLFW_KEY_EQUAL, Action::depth_up},    {GLFW_KEY_KP_ADD, Action::depth_up},
      {GLFW_KEY_MINUS, Action::depth_down},  {GLFW_KEY_KP_SUBTRACT, Action::depth_down},
      {GLFW_KEY_W, Action::fly_forward},     {GLFW_KEY_S, Action::fly_back},
      {GLFW_KEY_A, Action::fly_left},        {GLFW_KEY_D, Action::fly_right},
      {GLFW_KEY_E, Action::fly_up},          {GLFW_KEY_Q, Action::fly_down},
      {GLFW_KEY_F5, Action::test_fill_x},    {GLFW_KEY_F6, Action::test_fill_y},
      {GLFW_KEY_F7, Action::test_ray_direction}, {GLFW_KEY_F8, Action::scene_f8},
      {GLFW_KEY_F9, Action::scene_f9},
  };
  for (const auto& [k, a] : keys) c.keys[k] = a;
  return c;
}

ViewConfig parse_config(const std::string& text, const std::string& name, ViewConfig c) {
  CLI::ConfigBase format;
  // No arrays: a value is taken whole (a screenshot path may hold spaces; key lists are split
  // on ',' below), so every setting is one line and one input.
  format.arrayBounds('\n', '\n');
  std::istringstream in(text);
  std::map<Action, bool> rebound;
  int number = 0;
  // One line at a time: CLI11 keeps no line numbers, and errors name FILE:LINE.
  for (std::string line; std::getline(in, line);) {
    const std::string where = name + ":" + std::to_string(++number);
    std::istringstream one(line);
    const std::vector<CLI::ConfigItem> items = format.from_config(one);
    // Not a setting: a flag-like line without '=', an [section] ("--" closes it), or a line
    // CLI11 skips for being under 3 characters. Only blank lines and comments are skipped here.
    if (items.size() != 1 || items[0].name == "--" || line.find('=') == std::string::npos) {
      const std::string body = trim(line);
      if (body.empty() || body[0] == '#' || body[0] == ';') continue;
      throw Error(where, "expected 'setting = value', got '" + body + "'");
    }
    const std::string key = items[0].fullname(), value = items[0].inputs.at(0);
    if (value.empty()) throw Error(where, "'" + key + "' has no value");
    if (key == "width") {
      c.width = parse_uint(value, where, 1, kMaxImageSide);
    } else if (key == "height") {
      c.height = parse_uint(value, where, 1, kMaxImageSide);
    } else if (key == "spp") {
      c.spp = parse_uint(value, where, 1, kMaxSpp);
    } else if (key == "screenshot") {
      c.screenshot = value;
    } else if (key == "fly_speed") {
      c.fly_speed = parse_float(value, where);
    } else if (look_text(c.look, key) || look_number(c.look, key)) {
      set_look(c.look, key, value, where);
    } else if (key.rfind("key.", 0) == 0) {
      const std::string action = key.substr(4);
      const ActionName* found = nullptr;
      for (const auto& a : kActions)
        if (action == a.name) found = &a;
      if (!found) throw Error(where, "unknown setting '" + key + "' (known: " + known_settings() + ")");
      if (!rebound[found->action]) {  // an action named in the file loses its default keys
        std::erase_if(c.keys, [&](const auto& kv) { return kv.second == found->action; });
        rebound[found->action] = true;
      }
      for (std::string k : CLI::detail::split(value, ',')) {
        k = trim(k);
        const int code = key_code(k);
        if (code < 0) throw Error(where, "unknown key name '" + k + "' (A-Z, 0-9, F1-F25, ESCAPE, TAB, SPACE, MINUS, EQUAL, KP_ADD, ...)");
        c.keys[code] = found->action;
      }
    } else {
      throw Error(where, "unknown setting '" + key + "' (known: " + known_settings() + ")");
    }
  }
  return c;
}

ViewConfig read_config(const std::string& path, ViewConfig base) {
  std::ifstream f(path);
  if (!f) throw Error(path, "cannot read the config file");
  return parse_config(std::string(std::istreambuf_iterator<char>(f), {}), path, std::move(base));
}

}  // namespace raio::view
