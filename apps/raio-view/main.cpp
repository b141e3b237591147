// raio-view: the windowed preview. Library code throws raio::Error; only here is it printed,
// as one line, with a non-zero exit. Order of checks: command line, config file, output path,
// display, and only then GLFW and Vulkan, so every cheap mistake fails fast and headless runs
// fail with one clear line.
#include <charconv>
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "config.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "viewer.h"
#include "window.h"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"raio-view: interactive progressive preview of a scene (on the CPU, Vulkan devices, or both)", "raio-view"};
  app.set_version_flag("--version", std::string("raio-view ") + RAIO_VERSION);
  raio::view::ViewOptions o;
  o.backend.backend = "auto";
  std::string config_path;
  std::uint32_t width = 0, height = 0, spp = 0, depth = o.settings.depth;
  app.add_option("scene", o.scene, "glTF/GLB file, paper:f8, paper:f9 or gen:sphere:N")->capture_default_str();
  app.add_option("--config", config_path, "key = value file: width, height, spp, screenshot, fly_speed, key.ACTION");
  app.add_option("--width", width, "Window and image width (default: config, else 640)");
  app.add_option("--height", height, "Window and image height (default: config, else 480)");
  app.add_option("--spp", spp, "Samples to accumulate while still (default: config, else 64; --frames N: N)");
  app.add_option("--depth", depth, "Mirror bounces after the camera ray (+/- change it)")->capture_default_str();
  app.add_option("--camera", o.settings.camera, "Camera index in the file (-1: the first, or auto-framed)")
      ->capture_default_str();
  app.add_option("--seed", o.settings.seed, "Seed of the per-pixel sample sequence")->capture_default_str();
  app.add_option("--backend", o.backend.backend,
                 "Devices, as raio render's: cpu, vulkan, vulkan:N, a comma list, all or auto (Tab cycles cpu, vulkan, "
                 "both)")
      ->capture_default_str();
  app.add_option("--threads", o.backend.threads, "The CPU device's threads (0: all)")->capture_default_str();
  app.add_option("--device", o.backend.device, "Vulkan device index or name (renders and presents on it)");
  app.add_flag("--validation", o.backend.validation, "Enable Vulkan validation; fail on any message");
  auto* frames = app.add_option("--frames", o.frames, "Scripted: render and present N frames, then exit");
  app.add_option("--screenshot", o.screenshot, "Scripted: write the last presented image here (PNG or EXR)")
      ->needs(frames);
  frames->needs("--screenshot");
  std::vector<std::string> keys;
  app.add_option("--keys", keys, "Scripted: key presses FRAME:KEY, e.g. 0:TAB,0:F8 (before that frame's sample)")
      ->delimiter(',')
      ->needs(frames);
  app.add_flag("-q,--quiet", o.quiet, "No notes or summary line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  for (const std::string& k : keys) {
    const auto colon = k.find(':');
    std::uint32_t frame = 0;
    int code = -1;
    if (colon != std::string::npos) {
      auto [end, ec] = std::from_chars(k.data(), k.data() + colon, frame);
      if (ec == std::errc() && end == k.data() + colon && colon > 0) code = raio::view::key_code(k.substr(colon + 1));
    }
    if (code < 0) throw raio::Error("--keys", "'" + k + "' is not FRAME:KEY (e.g. 0:F8, 3:TAB)");
    o.keys.emplace_back(frame, code);
  }
  raio::view::ViewConfig config = raio::view::default_config();
  if (!config_path.empty()) config = raio::view::read_config(config_path, config);
  o.settings.width = width ? width : config.width;
  o.settings.height = height ? height : config.height;
  o.settings.spp = spp ? spp : (o.frames ? o.frames : config.spp);
  o.settings.depth = depth;
  raio::validate(o.settings);
  raio::validate_threads(o.backend.threads);
  if (!o.screenshot.empty()) raio::check_output_path(o.screenshot, {});
  if (!raio::view::display_available())
    throw raio::Error("", "no display (neither DISPLAY nor WAYLAND_DISPLAY is set); run it on a desktop, "
                                   "or under xvfb-run for scripted use; `raio render` needs none");

  raio::view::Viewer viewer(o, config);
  viewer.run();
  if (o.backend.validation) {
    const std::size_t n = raio::app::validation_messages();
    if (n > 0) throw raio::Error("--validation", std::to_string(n) + " Vulkan validation message(s)");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const raio::Error& e) {
    std::fprintf(stderr, "raio-view: error: %s\n", e.what());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "raio-view: error: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raio-view: error: %s\n", e.what());
  }
  return 1;
}
