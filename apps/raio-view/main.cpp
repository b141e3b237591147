// raio-view: the windowed preview. Library code throws raio::Error; only here (run_cli) is it
// printed, as one line, with exit status 2 for usage errors and 1 for the rest. Order of
// checks: command line, config file, output path, display, and only then GLFW and Vulkan, so
// every cheap mistake fails fast and headless runs fail with one clear line.
#include <charconv>
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli_main.h"
#include "completion.h"
#include "config.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "log.h"
#include "look_options.h"
#include "thread_count.h"
#include "version_text.h"
#include "viewer.h"
#include "window.h"

namespace {

struct Args {
  raio::view::ViewOptions o;
  std::string config_path;
  std::uint32_t width = 0, height = 0, spp = 0, depth = 0;
  std::vector<std::string> keys;
  raio::app::LookOptions look;  // the command line's; over the config file's
};

void run(Args& a) {
  raio::view::ViewOptions& o = a.o;
  o.quiet = !raio::app::log_enabled(raio::app::LogLevel::info);
  for (const std::string& k : a.keys) {
    const auto colon = k.find(':');
    std::uint32_t frame = 0;
    int code = -1;
    if (colon != std::string::npos) {
      auto [end, ec] = std::from_chars(k.data(), k.data() + colon, frame);
      if (ec == std::errc() && end == k.data() + colon && colon > 0) code = raio::view::key_code(k.substr(colon + 1));
    }
    if (code < 0) throw raio::UsageError("--keys", "'" + k + "' is not FRAME:KEY (e.g. 0:F8, 3:TAB)");
    o.keys.emplace_back(frame, code);
  }
  raio::view::ViewConfig config = raio::view::default_config();
  if (!a.config_path.empty()) config = raio::view::read_config(a.config_path, config);
  o.settings.width = a.width ? a.width : config.width;
  o.settings.height = a.height ? a.height : config.height;
  o.settings.spp = a.spp ? a.spp : (o.frames ? o.frames : config.spp);
  o.settings.depth = a.depth;
  // raio render's checks and meaning: a missing environment file fails here, before a window.
  o.display = raio::app::apply_look_options(a.look.over(config.look), o.settings);
  raio::validate(o.settings);
  o.backend.threads = raio::app::thread_count(o.backend.threads);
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
}

}  // namespace

int main(int argc, char** argv) {
  using raio::app::complete_choices;
  using raio::app::complete_files;
  CLI::App app{"raio-view: interactive progressive preview of a scene (on the CPU, Vulkan devices, or both)", "raio-view"};
  app.set_version_flag("--version", [] { return raio::app::version_text("raio-view"); },
                       "Print the version, git revision, build, SIMD path and Vulkan loader/driver versions");
  Args a;
  raio::view::ViewOptions& o = a.o;
  o.backend.backend = "auto";
  a.depth = o.settings.depth;
  complete_files(app.add_option("scene", o.scene, "glTF/GLB file, paper:f8, paper:f9, gen:sphere:N or gen:terrain:N")->capture_default_str());
  complete_files(app.add_option("--config", a.config_path,
                                "key = value file: width, height, spp, screenshot, fly_speed, key.ACTION, and the "
                                "look options below (background, environment, exposure, ...)"));
  app.add_option("--width", a.width, "Window and image width (default: config, else 640)");
  app.add_option("--height", a.height, "Window and image height (default: config, else 480)");
  app.add_option("--spp", a.spp, "Samples to accumulate while still (default: config, else 64; --frames N: N)");
  app.add_option("--depth", a.depth, "Mirror bounces after the camera ray (+/- change it)")->capture_default_str();
  app.add_option("--camera", o.settings.camera, "Camera index in the file (-1: the first, or auto-framed)")
      ->capture_default_str();
  app.add_option("--seed", o.settings.seed, "Seed of the per-pixel sample sequence")->capture_default_str();
  complete_choices(app.add_option("--backend", o.backend.backend,
                                  "Devices, as raio render's: cpu, vulkan, vulkan:N, a comma list, all or auto (Tab "
                                  "cycles cpu, vulkan, both)")
                       ->capture_default_str(),
                   {"auto", "cpu", "vulkan", "all", "cpu,vulkan"});
  app.add_option("--threads", o.backend.threads, std::string(raio::app::kThreadsHelp) + "; the CPU device's")
      ->capture_default_str();
  app.add_option("--device", o.backend.device, "Vulkan device index or name (renders and presents on it)");
  app.add_flag("--validation", o.backend.validation, "Enable Vulkan validation; fail on any message");
  auto* frames = app.add_option("--frames", o.frames, "Scripted: render and present N frames, then exit");
  complete_files(app.add_option("--screenshot", o.screenshot, "Scripted: write the last presented image here (PNG or EXR)")
                     ->needs(frames));
  frames->needs("--screenshot");
  app.add_option("--keys", a.keys, "Scripted: key presses FRAME:KEY, e.g. 0:TAB,0:F8 (before that frame's sample)")
      ->delimiter(',')
      ->needs(frames);
  raio::app::add_look_options(app, a.look);
  raio::app::add_log_options(app);
  raio::app::add_completion(app);
  app.callback([&a] { run(a); });
  return raio::app::run_cli(app, argc, argv);
}
