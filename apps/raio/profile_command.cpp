#include "profile_command.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include <unistd.h>

#include "backend_choice.h"
#include "cli_main.h"
#include "completion.h"
#include "data_files.h"
#include "log.h"
#include "suggest.h"
#include "cpu/cpu_backend.h"
#include "engine/error.h"
#include "engine/temp_file.h"
#include "profile_modes.h"
#include "scene_source.h"
#ifdef RAIO_HAS_VULKAN
#include "engine/vulkan/vulkan_backend.h"
#endif

namespace raio::app {

std::vector<Engine> engines_for(const ProfileOptions& o) {
  std::vector<std::string> backends = o.backends;
  if (backends.empty()) {
    backends.push_back("cpu");
#ifdef RAIO_HAS_VULKAN
    if (!vk::list_devices().empty()) backends.push_back("vulkan");
#endif
  }
  // CLI11 gives "cpu,vulkan" as one value and "cpu vulkan" as two: each value is one
  // configuration's device list.
  std::vector<int> threads = o.threads;
  // The profiler measures what it is asked to, oversubscribed or not; it only says so.
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  for (int t : threads)
    if (t > hw)
      log_note("--threads " + std::to_string(t) + ": more than the " + std::to_string(hw) +
               " hardware threads (oversubscribed)");
  if (threads.empty()) {
    threads.push_back(1);
    if (hw > 1) threads.push_back(hw);
  }
  return make_engines(expand_configs(backends, threads), o.device, o.validation, o.balance);
}

nlohmann::json header_json(const std::string& mode, const ProfileOptions& o) {
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&now));
  return {{"mode", mode},
          {"command", command_line()},
          {"date", date},
          {"host", cpu::cpu_description()},
          {"width", o.settings.width},
          {"height", o.settings.height},
          {"runs", o.runs},
          {"warmup", o.warmup}};
}

void add_tracks(std::vector<TraceTrack>& tracks, const std::vector<ConfigTimings>& timings) {
  auto add = [&](const std::string& name, const std::vector<TraceSlice>& slices) {
    auto it = std::find_if(tracks.begin(), tracks.end(), [&](const TraceTrack& k) { return k.name == name; });
    if (it == tracks.end()) it = tracks.insert(tracks.end(), TraceTrack{name, {}});
    it->slices.insert(it->slices.end(), slices.begin(), slices.end());
  };
  for (const auto& t : timings) {
    add(t.spec.label, t.trace);  // the frames
    for (const TraceTrack& d : t.device_tracks) add(d.name, d.slices);  // each device's tiles and passes
  }
}

ProfileOutput run_stage_profile(const ProfileOptions& o) {
  GltfOptions gltf;
  gltf.textures = !o.no_textures;
  Scene scene = load_scene_spec(o.scene, gltf);
  RenderJob job = make_render_job(scene, o.settings);
  std::vector<Engine> engines = engines_for(o);
  RunOptions ro;
  ro.runs = o.runs;
  ro.warmup = o.warmup;
  std::vector<ConfigTimings> t = time_configs(job, engines, ro);
  ProfileOutput out;
  if (!o.quiet) {
    std::printf("raio profile: %s, %ux%u, %u spp, %zu triangles (%s), %u runs after %u warm-up, interleaved\n",
                o.scene.c_str(), o.settings.width, o.settings.height, o.settings.spp, job.triangles,
                job.prepared.uses_bvh ? "bvh" : "list", o.runs, o.warmup);
    for (const auto& c : t) std::printf("  %-8s %s\n", c.spec.label.c_str(), c.device.c_str());
    print_timings_table(stdout, t);
  }
  out.json = header_json("profile", o);
  out.json["scene"] = o.scene;
  out.json["spp"] = o.settings.spp;
  out.json["triangles"] = job.triangles;
  out.json["accel"] = job.prepared.uses_bvh ? "bvh" : "list";
  out.json["method"] = intersect_method_name(o.settings.method);
  out.json["balance"] = o.balance;
  for (const auto& c : t) out.json["configs"].push_back(timings_json(c));
  out.csv = timings_csv_header() + timings_csv_rows(o.scene, t);
  add_tracks(out.tracks, t);
  return out;
}

namespace {

void check_writable(const std::string& flag, const std::string& path) {
  if (path.empty()) return;
  try {
    probe_folder(path);
  } catch (const Error& e) {
    throw Error(flag, e.what());
  }
}

// Through an exclusive temporary and a rename (engine/temp_file.h): a failed write never leaves
// half a file, and a link planted beside the target is never followed.
void write_file(const std::string& path, const std::string& text) {
  TempFile f(path, "tmp");
  f.write_all(text.data(), text.size());
  f.commit();
}

// tools/charts.py, installed as share/raio/charts.py beside the executable (data_files.h).
std::filesystem::path charts_script() { return data_file("charts.py", "--chart"); }

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Debian's matplotlib lives with the system Python; a pyenv or venv python3 first in PATH
// may lack it. RAIO_PYTHON overrides.
std::string python() {
  if (const char* p = std::getenv("RAIO_PYTHON")) return p;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

void draw_chart(const std::string& chart, const std::string& json_path) {
  const std::string cmd = quoted(python()) + " " + quoted(charts_script().string()) + " " + quoted(json_path) + " -o " + quoted(chart);
  if (std::system(cmd.c_str()) != 0) throw Error("--chart", "tools/charts.py failed for " + chart);
}

void run(ProfileOptions o) {
  const int modes = int(!o.suite.empty()) + int(o.accuracy) + int(o.stability);
  if (modes > 1) throw Error("profile", "choose one of --suite, --accuracy, --stability");
  if (!o.suite.empty() && o.suite != "paper")
    throw UsageError("--suite", "unknown suite '" + o.suite + "'" + did_you_mean(o.suite, {"paper"}) + " (paper)");
  if (o.runs < 1) throw UsageError("--runs", "must be at least 1");
  if (!o.chart.empty()) {
    const auto ext = std::filesystem::path(o.chart).extension().string();
    if (ext != ".png" && ext != ".svg") throw UsageError("--chart", o.chart + ": the chart must be .png or .svg");
    charts_script();
  }
  for (std::uint32_t s : o.spp_list)
    if (s < 1) throw UsageError("--spp-list", "samples per pixel must be at least 1");
  // Mode defaults keep each mode well under a minute on two cores; flags still win.
  if (o.accuracy || o.stability) {
    if (!o.width_set) o.settings.width = o.stability ? 64 : 64;
    if (!o.height_set) o.settings.height = o.settings.width;
    if (!o.runs_set) o.runs = o.accuracy ? 2 : 1;
    if (o.warmup == 2) o.warmup = 0;  // earlier points have run (and JIT-compiled) the same kernels
  }
  validate(o.settings);
  check_writable("--json", o.json);
  check_writable("--csv", o.csv);
  check_writable("--trace", o.trace);
  check_writable("--chart", o.chart);

  ProfileOutput out = !o.suite.empty() ? run_paper_suite(o)
                      : o.accuracy     ? run_accuracy(o)
                      : o.stability    ? run_stability(o)
                                       : run_stage_profile(o);
  if (o.validation && validation_messages() > 0)
    throw Error("--validation", std::to_string(validation_messages()) + " Vulkan validation message(s)");
  const std::string json_text = out.json.dump(2) + "\n";
  if (!o.json.empty()) write_file(o.json, json_text);
  if (!o.csv.empty()) write_file(o.csv, out.csv);
  if (!o.trace.empty()) write_file(o.trace, chrome_trace("raio profile", out.tracks).dump() + "\n");
  if (!o.chart.empty()) {
    std::string jp = o.json;
    if (jp.empty()) {
      jp = (std::filesystem::temp_directory_path() / ("raio-profile-" + std::to_string(::getpid()) + ".json")).string();
      write_file(jp, json_text);
    }
    draw_chart(o.chart, jp);
    if (o.json.empty()) std::filesystem::remove(jp);
  }
}

}  // namespace

void add_profile_command(CLI::App& app) {
  auto o = std::make_shared<ProfileOptions>();
  auto intersect = std::make_shared<std::string>("watertight");
  auto accel = std::make_shared<std::string>("auto");
  CLI::App* cmd = app.add_subcommand("profile", "Time every stage on every backend; the paper's suite; accuracy; stability");
  complete_files(cmd->add_option("scene", o->scene, "glTF/GLB file, paper:f8, paper:f9, gen:sphere:N or gen:terrain:N")->capture_default_str());
  cmd->add_option("--backend", o->backends,
                  "Configurations to compare, each a device list rendering one frame together: `--backend cpu "
                  "vulkan cpu,vulkan` is three (default: cpu and any Vulkan device, apart)");
  cmd->add_option("--threads", o->threads, "CPU thread counts to compare (default: 1 and all)")->delimiter(',');
  cmd->add_option("--balance", o->balance, "How a multi-device frame's tiles are dealt: guided or slabs")
      ->capture_default_str();
  cmd->add_option("--device", o->device, "Vulkan device index or name");
  cmd->add_flag("--validation", o->validation, "Enable Vulkan validation; fail on any message");
  cmd->add_flag("--no-textures", o->no_textures, "Ignore glTF textures (materials keep their factors)");
  auto* runs = cmd->add_option("--runs", o->runs, "Timed frames per configuration (accuracy: 2, stability: 1)")
                   ->capture_default_str();
  cmd->add_option("--warmup", o->warmup, "Untimed frames first")->capture_default_str();
  auto* w = cmd->add_option("--width", o->settings.width, "Image width (accuracy/stability default 64)")->capture_default_str();
  auto* h = cmd->add_option("--height", o->settings.height, "Image height")->capture_default_str();
  cmd->add_option("--spp", o->settings.spp, "Samples per pixel of the timed frames")->capture_default_str();
  cmd->add_option("--depth", o->settings.depth, "Mirror bounces")->capture_default_str();
  cmd->add_option("--seed", o->settings.seed, "Sample seed")->capture_default_str();
  cmd->add_option("--intersect", *intersect, "watertight or mt-epsilon")->capture_default_str();
  cmd->add_option("--accel", *accel, "auto, bvh or list")->capture_default_str();
  complete_files(cmd->add_option("--json", o->json, "Write the results as JSON"));
  complete_files(cmd->add_option("--csv", o->csv, "Write the results as CSV"));
  complete_files(cmd->add_option("--trace", o->trace, "Write a Chrome trace (chrome://tracing, Perfetto)"));
  complete_files(cmd->add_option("--chart", o->chart, "Draw a chart (.png or .svg) with tools/charts.py"));
  cmd->add_option("--suite", o->suite, "Run a test suite: paper (F5-F9)");
  cmd->add_option("--baseline", o->baseline, "Configuration the suite's speed-ups are relative to (default: the first)");
  cmd->add_flag("--accuracy", o->accuracy, "Frame time against error from a reference, over spp, method, accel, backend");
  cmd->add_option("--spp-list", o->spp_list, "--accuracy: samples per pixel to try")->delimiter(',');
  cmd->add_option("--reference-spp", o->reference_spp, "--accuracy: samples of each of the two references")
      ->capture_default_str();
  cmd->add_option("--threshold", o->threshold, "--accuracy: a pixel is off when an sRGB 8-bit channel differs by more")
      ->capture_default_str();
  cmd->add_option("--list-max", o->list_max, "--accuracy: try the list method up to this many triangles")
      ->capture_default_str();
  cmd->add_flag("--stability", o->stability, "Count holes, double hits, acne and drift on known failure cases");
  cmd->add_option("--accumulation-spp", o->accumulation_spp, "--stability: samples of the float accumulation case")
      ->capture_default_str();
  add_log_options(*cmd);
  cmd->callback([=] {
    ProfileOptions p = *o;
    p.quiet = !log_enabled(LogLevel::info);
    p.width_set = w->count() > 0;
    p.height_set = h->count() > 0;
    p.runs_set = runs->count() > 0;
    p.settings.method = parse_choice(*intersect, "--intersect", {"watertight", "mt-epsilon"}, parse_intersect_method);
    p.settings.accel = parse_choice(*accel, "--accel", {"auto", "bvh", "list"}, parse_accel);
    run(p);
  });
}

}  // namespace raio::app
