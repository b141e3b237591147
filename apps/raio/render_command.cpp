#include "render_command.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <span>

#include "backend_choice.h"
#include "engine/display_transform.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "engine/renderer.h"
#include "engine/stats_json.h"
#include "engine/temp_file.h"
#include "progress.h"
#include "scene_source.h"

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
  bool quiet = false;
  bool allow_external_uris = false;
  std::string ambient;     // grey level, R,G,B or env
  std::string background;  // R,G,B or a grey level
  std::string tonemap = "clamp";
  float exposure = 0.0f;
  int scene_index = -1;
  bool no_textures = false;
};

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

// "v" or "r,g,b": finite numbers, for colour options.
glm::vec3 parse_color(const std::string& text, const char* flag) {
  std::vector<float> v;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = text.find(',', at);
    const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    char* end = nullptr;
    const float f = std::strtof(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(f))
      throw Error(flag, "'" + text + "' is not a number or R,G,B");
    v.push_back(f);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (v.size() == 1) return glm::vec3(v[0]);
  if (v.size() != 3) throw Error(flag, "'" + text + "' must be one number or three (R,G,B)");
  return glm::vec3(v[0], v[1], v[2]);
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
  RenderSettings s = o.settings;
  s.method = parse_intersect_method(o.intersect);
  s.accel = parse_accel(o.accel);
  s.aov = !o.aov.empty();
  if (o.ambient == "env")
    s.ambient_from_environment = true;
  else if (!o.ambient.empty())
    s.ambient = parse_color(o.ambient, "--ambient");
  if (!o.background.empty()) s.background = parse_color(o.background, "--background");
  DisplayTransform display;
  display.tonemap = parse_tonemap(o.tonemap);
  if (!std::isfinite(o.exposure) || std::abs(o.exposure) > 64.0f)
    throw Error("--exposure", "must be a finite number of stops in [-64, 64]");
  display.exposure = o.exposure;
  validate(s);
  validate_threads(o.backend.threads);
  // Everything that can fail cheaply fails before the render starts.
  const ImageFormat format = check_output_path(o.output, o.aov);
  if (!o.stats.empty()) check_writable_file(o.stats);
  GltfOptions gltf;
  gltf.allow_external_uris = o.allow_external_uris;
  gltf.scene = o.scene_index;
  gltf.textures = !o.no_textures;
  Scene scene = load_scene_spec(o.scene, gltf);
  if (!o.quiet)
    for (const auto& w : scene.warnings) std::fprintf(stderr, "raio: warning: %s: %s\n", scene.source.c_str(), w.c_str());
  if (!o.quiet && (scene.dropped_degenerate || scene.dropped_nonfinite))
    std::fprintf(stderr, "raio: warning: %s: dropped %zu zero-area and %zu non-finite triangles\n",
                 scene.source.c_str(), scene.dropped_degenerate, scene.dropped_nonfinite);
  RenderJob job = make_render_job(scene, s);

  const SchedulerOptions scheduling = scheduler_options(o.balance);
  DeviceSet devices = make_devices(o.backend);
  // Notes only once nothing else can fail before rendering: a bad flag stays a one-line error.
  if (!o.quiet)
    for (const auto& n : job.notes) std::fprintf(stderr, "raio: note: %s\n", n.c_str());
  if (!o.quiet && !devices.reason.empty()) {
    std::string names;
    for (const auto& d : devices.devices) names += (names.empty() ? "" : ",") + d->id();
    std::fprintf(stderr, "raio: backend %s (%s)\n", names.c_str(), devices.reason.c_str());
  }
  for (const auto& d : devices.devices) d->load_scene(job.prepared);  // once per device
  TileScheduler scheduler(devices.pointers(), scheduling);
  // The image is written band by band as the devices finish them (memory grows with a band,
  // not the frame) into a temporary that only becomes o.output once everything below has worked.
  // It is opened with the first band: a frame that fails before (every device lost) leaves no
  // half-begun file for the image library to complain about.
  const PixelRect region = frame_region(s);
  std::optional<ImageWriter> writer;
  auto image = [&]() -> ImageWriter& {
    if (!writer) writer.emplace(o.output, region.w, region.h, o.aov);
    return *writer;
  };
  Progress progress("rendering", !o.quiet);
  FrameCallbacks cb;
  cb.progress = [&](double f) { progress.update(f); };
  cb.sink = [&](std::size_t, std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov) {
    // Exposure and tone mapping for 8-bit output; EXR stays linear.
    if (format != ImageFormat::png || display.identity()) {
      image().write(radiance, aov);
      return;
    }
    std::vector<glm::vec3> shown(radiance.begin(), radiance.end());
    apply_display_transform(shown, display);
    image().write(shown, aov);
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
  RenderResult result = render_frame(job, scheduler, cb);
  progress.finish();
  for (const std::string& w : result.stats.warnings) std::fprintf(stderr, "raio: warning: %s\n", w.c_str());
  if (o.backend.validation && validation_messages() > 0)
    throw Error("--validation", std::to_string(validation_messages()) + " Vulkan validation message(s)");

  std::unique_ptr<TempFile> stats;
  if (!o.stats.empty()) {
    stats = std::make_unique<TempFile>(o.stats, "tmp");
    const std::string text = stats_json(job, result).dump(2) + "\n";
    stats->write_all(text.data(), text.size());
  }
  image().finish();
  if (stats) stats->commit();
  const FrameStats& st = result.stats;
  if (!o.quiet)
    std::printf("raio: %s %ux%u %u spp, %zu triangles, %s: %s; frame %.1f ms, %.2f Mrays/s -> %s\n",
                device_summary(st).c_str(), result.width, result.height, s.spp, job.triangles,
                job.prepared.uses_bvh ? "bvh" : "list", stage_summary(st).c_str(), st.frame_ms, st.mrays_per_s(),
                o.output.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a glTF 2.0 scene (or a built-in one) to PNG or EXR");
  cmd->add_option("scene", o->scene, "glTF/GLB file, paper:f8, paper:f9 or gen:sphere:N")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output image (.png sRGB 8-bit, .exr linear float)")->capture_default_str();
  cmd->add_option("--width", o->settings.width, "Image width in pixels")->capture_default_str();
  cmd->add_option("--height", o->settings.height, "Image height in pixels")->capture_default_str();
  cmd->add_option("--spp", o->settings.spp, "Samples per pixel (1: pixel centres; more: stratified jitter)")
      ->capture_default_str();
  cmd->add_option("--depth", o->settings.depth, "Mirror bounces after the camera ray")->capture_default_str();
  cmd->add_option("--threads", o->backend.threads, "The CPU device's threads (0: all; at most 4096; lavapipe's are LP_NUM_THREADS)")
      ->capture_default_str();
  cmd->add_option("--backend", o->backend.backend,
                  "Devices, a comma list: cpu, vulkan, vulkan:INDEX, vulkan:NAME; or all, or auto (every hardware "
                  "GPU, else the CPU)")
      ->capture_default_str();
  cmd->add_option("--balance", o->balance, "How tiles are dealt over devices: guided or slabs (see docs/hybrid.md)")
      ->capture_default_str();
  cmd->add_option("--cpu-batch", o->backend.cpu_batch,
                  "CPU pixels per batch (default 2048; the tile size streams each pass over the whole tile)");
  cmd->add_option("--device", o->backend.device, "The Vulkan device `vulkan` means: index or name (see raio info)");
  cmd->add_flag("--validation", o->backend.validation, "Enable Vulkan validation; fail on any message");
  cmd->add_option("--camera", o->settings.camera, "Camera index in the file (-1: the first, or auto-framed)")
      ->capture_default_str();
  cmd->add_option("--seed", o->settings.seed, "Seed of the per-pixel sample sequence")->capture_default_str();
  cmd->add_option("--intersect", o->intersect, "watertight or mt-epsilon (the paper's method)")->capture_default_str();
  cmd->add_option("--accel", o->accel, "auto, bvh or list")->capture_default_str();
  cmd->add_option("--stats", o->stats, "Write per-stage statistics as JSON");
  cmd->add_option("--aov", o->aov, "Extra EXR channels: depth,normal,albedo,primid")->delimiter(',');
  cmd->add_option("--ambient", o->ambient,
                  "Ambient light of the paper's model: a grey level, R,G,B, or env (the environment's mean)");
  cmd->add_option("--background", o->background, "Radiance seen where rays miss: R,G,B or a grey level (default 0)");
  cmd->add_option("--environment", o->settings.environment,
                  "Equirectangular environment (EXR, HDR, ...) seen by camera and mirror rays that miss");
  cmd->add_option("--environment-rotation", o->settings.environment_rotation, "Environment rotation about +Y, degrees")
      ->capture_default_str();
  cmd->add_option("--environment-scale", o->settings.environment_scale, "Environment radiance multiplier")
      ->capture_default_str();
  cmd->add_option("--exposure", o->exposure, "Exposure in stops (EV) for PNG output; EXR stays linear")
      ->capture_default_str();
  cmd->add_option("--tonemap", o->tonemap, "PNG tone mapping: clamp, pbr-neutral (Khronos PBR Neutral) or agx")
      ->capture_default_str();
  cmd->add_flag("--no-textures", o->no_textures, "Ignore glTF textures: materials keep their factors");
  cmd->add_option("--scene", o->scene_index, "Scene of a multi-scene glTF file (-1: its default scene)")
      ->capture_default_str();
  cmd->add_option("--print-graph", o->print_graph, "Print the frame graph (text or dot) before rendering")
      ->expected(0, 1)
      ->default_str("text")
      ->check(CLI::IsMember({"text", "dot", ""}));
  cmd->add_flag("-q,--quiet", o->quiet, "No progress, notes or summary");
  cmd->add_flag("--allow-external-uris", o->allow_external_uris,
                "Let a glTF file's buffer URIs leave its folder (.., absolute paths, file:)");
  cmd->callback([o] { run(*o); });
}

}  // namespace raio::app
