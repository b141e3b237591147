#include "render_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <span>

#include "backend_choice.h"
#include "cli_main.h"
#include "completion.h"
#include "crop_option.h"
#include "crop_stream.h"
#include "engine/display_transform.h"
#include "frame_output.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "engine/render_metadata.h"
#include "engine/renderer.h"
#include "engine/stats_json.h"
#include "engine/temp_file.h"
#include "log.h"
#include "look_options.h"
#include "progress.h"
#include "scene_source.h"
#include "stop_signal.h"
#include "suggest.h"
#include "thread_count.h"
#include "version_text.h"

namespace raio::app {
namespace {

struct RenderOptions {
  std::string scene = kDefaultScene;
  std::string output = "raio.png";
  RenderSettings settings;
  BackendRequest backend;
  std::string intersect = "watertight";
  std::string accel = "auto";
  std::string stats;
  std::vector<std::string> aov;
  std::string print_graph;  // "", text or dot
  std::string balance = "guided";
  bool allow_external_uris = false;
  LookOptions look;  // --ambient, --background, --environment*, --exposure, --tonemap
  int scene_index = -1;
  bool no_textures = false;
  std::string look_at;      // EX,EY,EZ,TX,TY,TZ[,UX,UY,UZ]
  float fov = 0.0f;         // degrees, vertical; 0: the camera's
  double time_limit = 0.0;  // seconds; 0: none
  bool height_set = false;  // else it follows --width and the camera's aspect
  std::optional<std::string> crop;         // X0,Y0,X1,Y1
  std::optional<std::string> crop_window;  // FX0,FX1,FY0,FY1
  bool crops_from_stdin = false;
  OutputOptions image;  // --bit-depth, --exr-type, --alpha
};

// The crop as the renderer's region (empty: the whole frame).
PixelRect crop_region(const RenderOptions& o, const RenderSettings& s) {
  if (o.crop && o.crop_window) throw Error("--crop", "give --crop or --crop-window, not both");
  if (o.crop) return parse_crop(*o.crop, s.width, s.height);
  if (o.crop_window) return parse_crop_window(*o.crop_window, s.width, s.height);
  return {};
}

// Milliseconds since t, and t moved to now.
double lap_ms(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}
// "cpu 64% (x86-64, ...), vulkan:0 36% (llvmpipe ...)": each device and its share of the frame.
std::string device_summary(const FrameStats& s) {
  std::string out;
  char buf[64];
  for (const DeviceStats& d : s.devices) {
    std::snprintf(buf, sizeof buf, " %.0f%%", 100.0 * d.share);
    out += (out.empty() ? "" : ", ") + d.id + (d.failed ? " failed" : buf) + " (" + d.device + ")";
  }
  return out;
}

std::string ms_since(std::chrono::steady_clock::time_point t0) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f ms", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  return buf;
}

std::string stage_summary(const FrameStats& s) {
  std::string out;
  char buf[96];
  for (const auto& st : s.stages) {
    std::snprintf(buf, sizeof buf, "%s%s %.2f ms", out.empty() ? "" : ", ", st.name.c_str(), st.ms);
    out += buf;
  }
  return out;
}

void run(const RenderOptions& o) {
  auto clock = std::chrono::steady_clock::now();
  RenderSettings s = o.settings;
  s.method = parse_choice(o.intersect, "--intersect", {"watertight", "mt-epsilon"}, parse_intersect_method);
  s.accel = parse_choice(o.accel, "--accel", {"auto", "bvh", "list"}, parse_accel);
  s.aov = !o.aov.empty();
  s.alpha = o.image.alpha;
  const DisplayTransform display = apply_look_options(o.look, s);
  if (!o.look_at.empty()) s.view = parse_look_at(o.look_at);
  s.view.fov_deg = o.fov;
  if (!std::isfinite(o.time_limit) || o.time_limit < 0.0 || o.time_limit > 1e9)
    throw UsageError("--time-limit", "must be a number of seconds >= 0 (0: none)");
  validate(s);
  BackendRequest backend = o.backend;
  backend.threads = thread_count(o.backend.threads);
  // Everything that can fail cheaply fails before the render starts.
  check_output_options(o.image);  // also for --crops-from-stdin, whose outputs come later
  const ImageFormat format = o.crops_from_stdin ? ImageFormat{} : check_output_path(o.output, o.aov, o.image);
  if (!o.stats.empty()) check_writable_file(o.stats);
  GltfOptions gltf;
  gltf.allow_external_uris = o.allow_external_uris;
  gltf.scene = o.scene_index;
  gltf.textures = !o.no_textures;
  // Where a process's time goes (raio-farm reports it per task): load, prepare, render, write.
  lap_ms(clock);
  const auto t_load = std::chrono::steady_clock::now();
  Scene scene = load_scene_spec(o.scene, gltf);
  const double load_ms = lap_ms(clock);
  for (const auto& w : scene.warnings) log_warning(scene.source + ": " + w);
  if (scene.dropped_degenerate || scene.dropped_nonfinite)
    log_warning(scene.source + ": dropped " + std::to_string(scene.dropped_degenerate) + " zero-area and " +
                std::to_string(scene.dropped_nonfinite) + " non-finite triangles");
  log_debug(scene.source + ": loaded in " + ms_since(t_load) + ", " + std::to_string(scene.triangles.size()) +
            " triangles, " + std::to_string(scene.cameras.size()) + " camera(s)");
  if (!o.height_set) {
    s.height = height_for_width(scene, s.camera, s.width);
    validate(s);
  }
  // The crop is known once the height is (it may follow the camera's aspect).
  s.region = crop_region(o, s);
  if (o.crops_from_stdin && (!s.region.empty() || !o.stats.empty() || !o.print_graph.empty()))
    throw UsageError("--crops-from-stdin", "reads its crops and outputs from stdin: drop --crop, --crop-window, --stats "
                                           "and --print-graph");
  const auto t_job = std::chrono::steady_clock::now();
  RenderJob job = make_render_job(scene, s);
  log_debug("prepared in " + ms_since(t_job) + ": " + (job.prepared.uses_bvh ? "bvh" : "list") + ", " +
            std::to_string(job.prepared.nodes.size()) + " nodes, " + std::to_string(job.prepared.lights.size()) +
            " light(s), camera '" + job.camera_name + "'");

  const SchedulerOptions scheduling = scheduler_options(o.balance);
  DeviceSet devices = make_devices(backend);
  // Notes only once nothing else can fail before rendering: a bad flag stays a one-line error.
  for (const auto& n : job.notes) log_note(n);
  if (!devices.reason.empty()) {
    std::string names;
    for (const auto& d : devices.devices) names += (names.empty() ? "" : ",") + d->id();
    log_info("backend " + names + " (" + devices.reason + ")");
  }
  for (const auto& d : devices.devices) d->load_scene(job.prepared);  // once per device
  const double prepare_ms = lap_ms(clock);
  TileScheduler scheduler(devices.pointers(), scheduling);
  auto check_validation = [&] {
    if (o.backend.validation && validation_messages() > 0)
      throw Error("--validation", std::to_string(validation_messages()) + " Vulkan validation message(s)");
  };
  if (o.crops_from_stdin) {
    const nlohmann::json ready = {{"ready", true},          {"load_ms", load_ms},     {"prepare_ms", prepare_ms},
                                  {"width", s.width},       {"height", s.height},     {"cameras", scene.cameras.size()},
                                  {"triangles", job.triangles}, {"version", version_line("raio")}};
    std::printf("%s\n", ready.dump().c_str());
    std::fflush(stdout);
    serve_crops(job, scheduler, o.aov, display, check_validation, std::cin, stdout, o.image);
    return;
  }
  // The image is written band by band as the devices finish them (memory grows with a band,
  // not the frame) into a temporary that only becomes o.output once everything below has
  // worked. A crop is placed in the full frame (EXR's data window).
  FrameOutput image(o.output, format, frame_region(s), s.width, s.height, o.aov, display, o.image);
  Progress progress("rendering", log_enabled(LogLevel::info));
  FrameCallbacks cb;
  cb.progress = [&](double f) { progress.update(f); };
  cb.sink = [&](std::size_t, std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov) {
    image.write(radiance, aov);
  };
  bool printed = false;
  cb.started = [&](const TileScheduler& d) {
    // The graphs the devices run, as they were built for the frame (once, not per band).
    if (o.print_graph.empty() || printed) return;
    printed = true;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d.failed(i)) continue;
      if (d.size() > 1) std::cout << "device " << d.device(i).id() << ": ";
      std::cout << (o.print_graph == "dot" ? d.graph(i).graph.to_graphviz() : d.graph(i).graph.to_text());
    }
    std::cout.flush();
  };
  // Ctrl-C or a time limit ends the render after a whole sample pass; the metadata (samples
  // reached, render time) is known before the first band is written.
  cb.control.time_limit_s = o.time_limit;
  cb.control.stop = &stop_on_signals();
  cb.control.sampled = [&](const FrameStats& sampled) {
    progress.finish();
    set_render_metadata(image.writer(), job, sampled);
  };
  log_debug("rendering: Ctrl-C stops after the sample pass in flight, a second one at once");
  RenderResult result = render_frame(job, scheduler, cb);
  progress.finish();
  for (const std::string& w : result.stats.warnings) log_warning(w);
  check_validation();

  const double write_ms = image.write_ms();
  const double render_ms = lap_ms(clock) - write_ms;
  std::unique_ptr<TempFile> stats;
  if (!o.stats.empty()) {
    nlohmann::json j = stats_json(job, result);
    const PixelRect& r = result.region;
    j["image"] = {{"width", s.width}, {"height", s.height}};
    j["crop"] = {{"x0", r.x}, {"y0", r.y}, {"x1", r.x + r.w}, {"y1", r.y + r.h}};
    j["cameras"] = scene.cameras.size();
    j["process_ms"] = {{"load", load_ms}, {"prepare", prepare_ms}, {"render", render_ms}, {"write", write_ms}};
    stats = std::make_unique<TempFile>(o.stats, "tmp");
    const std::string text = j.dump(2) + "\n";
    stats->write_all(text.data(), text.size());
  }
  image.finish();
  if (stats) stats->commit();
  const FrameStats& st = result.stats;
  for (const auto& pt : st.passes)
    log_debug("pass " + pt.pass + ": " + std::to_string(pt.ms) + " ms, " + std::to_string(pt.items) + " items");
  const std::string crop = s.region.empty() ? std::string() : " crop " + result.region.text();
  if (log_enabled(LogLevel::info))
    std::printf("raio: %s %ux%u%s %u spp, %zu triangles, %s: %s; frame %.1f ms, %.2f Mrays/s -> %s\n",
                device_summary(st).c_str(), s.width, s.height, crop.c_str(), st.spp, job.triangles,
                job.prepared.uses_bvh ? "bvh" : "list", stage_summary(st).c_str(), st.frame_ms, st.mrays_per_s(),
                o.output.c_str());
  if (st.stopped == "time limit")
    log_note("--time-limit " + std::to_string(o.time_limit) + " s: stopped after " + std::to_string(st.spp) + " of " +
             std::to_string(s.spp) + " samples per pixel");
  if (stop_signal() != 0)
    throw ExitStatus(128 + stop_signal(), "interrupted: wrote " + std::to_string(st.spp) + " of " + std::to_string(s.spp) +
                                              " samples per pixel to " + o.output);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a glTF 2.0 scene (or a built-in one) to an image (PNG, EXR, JPEG, TIFF, HDR, ...)");
  complete_files(cmd->add_option("scene", o->scene, "glTF/GLB file, paper:f8, paper:f9, gen:sphere:N or gen:terrain:N")
                     ->capture_default_str());
  complete_files(cmd->add_option("-o,--output", o->output,
                                 "Output image, any format OpenImageIO writes, by extension (.png, .jpg, .tif, .exr, "
                                 ".hdr, ...: see below)")
                     ->capture_default_str());
  cmd->add_option("--bit-depth", o->image.bit_depth,
                  "Bits per channel of display-referred files: 8 (default) or 16 (PNG, TIFF, ...); 32: linear float TIFF");
  complete_choices(cmd->add_option("--exr-type", o->image.exr_type, "EXR pixel type: half or float (default float)"),
                   {"half", "float"});
  cmd->footer(kOutputFormatsHelp);
  cmd->add_option("--width", o->settings.width, "Image width in pixels")->capture_default_str();
  auto* height = cmd->add_option("--height", o->settings.height,
                                 "Image height in pixels (default: --width over the camera's aspect ratio)")
                     ->capture_default_str();
  cmd->add_option("--spp", o->settings.spp, "Samples per pixel (1: pixel centres; more: stratified jitter)")
      ->capture_default_str();
  cmd->add_option("--depth", o->settings.depth, "Mirror bounces after the camera ray")->capture_default_str();
  cmd->add_option("--threads", o->backend.threads,
                  std::string(kThreadsHelp) + "; the CPU device's (lavapipe's are LP_NUM_THREADS)")
      ->capture_default_str();
  complete_choices(cmd->add_option("--backend", o->backend.backend,
                                   "Devices, a comma list: cpu, vulkan, vulkan:INDEX, vulkan:NAME; or all, or auto (every "
                                   "hardware GPU, else the CPU)")
                       ->capture_default_str(),
                   {"auto", "cpu", "vulkan", "all", "cpu,vulkan"});
  complete_choices(cmd->add_option("--balance", o->balance, "How tiles are dealt over devices: guided or slabs (see docs/hybrid.md)")
                       ->capture_default_str(),
                   {"guided", "slabs"});
  cmd->add_option("--cpu-batch", o->backend.cpu_batch,
                  "CPU pixels per batch (default 2048; the tile size streams each pass over the whole tile)");
  cmd->add_option("--device", o->backend.device, "The Vulkan device `vulkan` means: index or name (see raio info)");
  cmd->add_flag("--validation", o->backend.validation, "Enable Vulkan validation; fail on any message");
  cmd->add_option("--camera", o->settings.camera, "Camera index in the file (-1: the first, or auto-framed)")
      ->capture_default_str();
  cmd->add_option("--seed", o->settings.seed, "Seed of the per-pixel sample sequence")->capture_default_str();
  cmd->add_option("--look-at", o->look_at,
                  "Camera placement EX,EY,EZ,TX,TY,TZ[,UX,UY,UZ]: eye, target, up (default +Y), over the scene's camera");
  cmd->add_option("--fov", o->fov, "Vertical field of view in degrees (0 < fov < 180), over the camera's");
  cmd->add_option("--time-limit", o->time_limit,
                  "Seconds: stop after the last whole sample pass that fits and write that image (0: none)")
      ->capture_default_str();
  complete_choices(
      cmd->add_option("--intersect", o->intersect, "watertight or mt-epsilon (the paper's method)")->capture_default_str(),
      {"watertight", "mt-epsilon"});
  complete_choices(cmd->add_option("--accel", o->accel, "auto, bvh or list")->capture_default_str(), {"auto", "bvh", "list"});
  complete_files(cmd->add_option("--stats", o->stats, "Write per-stage statistics as JSON"));
  complete_choices(cmd->add_option("--aov", o->aov,
                                   "Extra EXR channels, means over the samples (docs/aov.md): depth (distance along "
                                   "the camera ray, channel depth), z (camera-space depth, channel Z), normal, albedo "
                                   "(Open Image Denoise's rules: seen through mirrors), primid (sample 0's id)")
                       ->delimiter(','),
                   aov_names());
  cmd->add_flag("--alpha", o->image.alpha,
                "Alpha channel: the fraction of camera rays that hit (PNG RGBA, EXR A; the background adds none)");
  add_look_options(*cmd, o->look);
  cmd->add_flag("--no-textures", o->no_textures, "Ignore glTF textures: materials keep their factors");
  cmd->add_option("--scene", o->scene_index, "Scene of a multi-scene glTF file (-1: its default scene)")
      ->capture_default_str();
  complete_choices(cmd->add_option("--print-graph", o->print_graph, "Print the frame graph (text or dot) before rendering")
                       ->expected(0, 1)
                       ->default_str("text")
                       ->check(CLI::IsMember({"text", "dot", ""})),
                   {"text", "dot"});
  cmd->add_option("--crop", o->crop,
                  "Render only pixels X0 <= x < X1, Y0 <= y < Y1 of the full frame (same camera and samples)");
  cmd->add_option("--crop-window", o->crop_window,
                  "Render only the normalised window FX0,FX1,FY0,FY1 of the frame (pbrt's --cropwindow)");
  cmd->add_flag("--crops-from-stdin", o->crops_from_stdin,
                "Load the scene once, then render one crop per stdin line 'X0,Y0,X1,Y1 OUTPUT', answering a JSON "
                "line each on stdout (raio-farm's resident workers)");
  add_log_options(*cmd);
  cmd->add_flag("--allow-external-uris", o->allow_external_uris,
                "Let a glTF file's buffer URIs leave its folder (.., absolute paths, file:)");
  cmd->callback([o, height] {
    o->height_set = height->count() > 0;
    run(*o);
  });
}

}  // namespace raio::app
