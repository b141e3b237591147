// What rays that miss the scene see and how an 8-bit image shows radiance: --ambient,
// --background, --environment (with its rotation and scale), --exposure and --tonemap, defined
// once for `raio render` and raio-view (and its config file), checked once for them and the
// Python module, so the same value means the same thing, or fails with the same line, in each.
#pragma once
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "engine/display_transform.h"
#include "engine/render_settings.h"

namespace CLI {
class App;
}

namespace raio::app {

// As given; an empty optional takes the default (black, none, 0 EV, clamp).
struct LookOptions {
  std::optional<std::string> ambient;     // a grey level, R,G,B or env
  std::optional<std::string> background;  // R,G,B or a grey level
  std::optional<std::string> environment;  // equirectangular image file
  std::optional<float> environment_rotation;  // degrees about +Y
  std::optional<float> environment_scale;
  std::optional<float> exposure;  // EV stops
  std::optional<std::string> tonemap;  // clamp, pbr-neutral, agx
  // Each value of this one, else base's (raio-view: the command line over its config file).
  LookOptions over(const LookOptions& base) const;
};

// The seven options on cmd, with raio render's help and completion.
void add_look_options(CLI::App& cmd, LookOptions& o);

// Puts the ambient, background and environment choices into s (range-checked with the rest
// of s by validate(RenderSettings)) and returns the display transform. Throws UsageError naming the
// option for a value that is not a colour, an unknown tone mapping or an exposure out of
// range, and Error(FILE, "environment file not found") before any scene is loaded.
DisplayTransform apply_look_options(const LookOptions& o, RenderSettings& s);

// "v" or "r,g,b" of finite numbers; UsageError(flag, ...) otherwise.
glm::vec3 parse_color(const std::string& text, const char* flag);

// --exposure and --tonemap checked: UsageError("--exposure" / "--tonemap", ...).
DisplayTransform display_transform(float exposure, const std::string& tonemap);

}  // namespace raio::app
