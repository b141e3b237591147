#include "look_options.h"

#include <cmath>
#include <cstdlib>
#include <vector>

#include <CLI/CLI.hpp>

#include "completion.h"
#include "engine/error.h"
#include "engine/texture_decode.h"

namespace raio::app {

LookOptions LookOptions::over(const LookOptions& base) const {
  LookOptions o = *this;
  auto fill = [](auto& mine, const auto& theirs) {
    if (!mine) mine = theirs;
  };
  fill(o.ambient, base.ambient);
  fill(o.background, base.background);
  fill(o.environment, base.environment);
  fill(o.environment_rotation, base.environment_rotation);
  fill(o.environment_scale, base.environment_scale);
  fill(o.exposure, base.exposure);
  fill(o.tonemap, base.tonemap);
  return o;
}

void add_look_options(CLI::App& cmd, LookOptions& o) {
  cmd.add_option("--ambient", o.ambient,
                 "Ambient light of the paper's model: a grey level, R,G,B, or env (the environment's mean)");
  cmd.add_option("--background", o.background, "Radiance seen where rays miss: R,G,B or a grey level (default 0)");
  complete_files(cmd.add_option("--environment", o.environment,
                                "Equirectangular environment (EXR, HDR, ...) seen by camera and mirror rays that miss"));
  cmd.add_option("--environment-rotation", o.environment_rotation, "Environment rotation about +Y, degrees (default 0)");
  cmd.add_option("--environment-scale", o.environment_scale, "Environment radiance multiplier (default 1)");
  cmd.add_option("--exposure", o.exposure,
                 "Exposure in stops (EV) for 8-bit images (PNG, the preview); EXR stays linear (default 0)");
  complete_choices(cmd.add_option("--tonemap", o.tonemap,
                                  "Tone mapping of 8-bit images: clamp (default), pbr-neutral (Khronos PBR Neutral) or agx"),
                   {"clamp", "pbr-neutral", "agx"});
}

glm::vec3 parse_color(const std::string& text, const char* flag) {
  std::vector<float> v;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = text.find(',', at);
    const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    char* end = nullptr;
    const float f = std::strtof(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(f))
      throw UsageError(flag, "'" + text + "' is not a number or R,G,B");
    v.push_back(f);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (v.size() == 1) return glm::vec3(v[0]);
  if (v.size() != 3) throw UsageError(flag, "'" + text + "' must be one number or three (R,G,B)");
  return glm::vec3(v[0], v[1], v[2]);
}

DisplayTransform display_transform(float exposure, const std::string& tonemap) {
  DisplayTransform display;
  display.tonemap = parse_tonemap(tonemap);
  if (!std::isfinite(exposure) || std::abs(exposure) > 64.0f)
    throw UsageError("--exposure", "must be a finite number of stops in [-64, 64]");
  display.exposure = exposure;
  return display;
}

DisplayTransform apply_look_options(const LookOptions& o, RenderSettings& s) {
  if (o.ambient == "env")
    s.ambient_from_environment = true;
  else if (o.ambient && !o.ambient->empty())
    s.ambient = parse_color(*o.ambient, "--ambient");
  if (o.background && !o.background->empty()) s.background = parse_color(*o.background, "--background");
  s.environment = o.environment.value_or("");
  s.environment_rotation = o.environment_rotation.value_or(0.0f);
  s.environment_scale = o.environment_scale.value_or(1.0f);
  const DisplayTransform display = display_transform(o.exposure.value_or(0.0f), o.tonemap.value_or("clamp"));
  if (!s.environment.empty()) check_environment_file(s.environment);
  return display;
}

}  // namespace raio::app
