// The profiler's measuring loop: configurations (a device list x the CPU's thread count), each
// made once and given the scene once, then rendered run by run in turn, so drift of a shared
// machine hits every configuration alike. A configuration of several devices renders each
// frame over all of them (one scheduler, kept across runs). Summaries go to a table, JSON, CSV
// and a trace with one track per device.
#pragma once
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/backend.h"
#include "chrome_trace.h"
#include "engine/renderer.h"
#include "engine/tile_scheduler.h"

namespace raio::app {

struct ConfigSpec {
  std::string devices;  // the device list: "cpu", "vulkan", "cpu,vulkan:1"
  std::string backend;  // the devices' backends, "+"-joined: cpu, vulkan, cpu+vulkan
  int threads = 0;      // the CPU device's; 0 without one
  std::string label;    // "cpu-1t", "vulkan", "cpu-1t+vulkan"
};

// A configuration per device list, once per thread count when it has the CPU (lavapipe's
// thread count is LP_NUM_THREADS). Throws raio::Error("--backend" / "--threads") for bad
// lists, repeats and counts below 1.
std::vector<ConfigSpec> expand_configs(const std::vector<std::string>& device_lists, const std::vector<int>& threads);

struct Engine {
  ConfigSpec spec;
  std::vector<std::unique_ptr<Backend>> devices;
  std::unique_ptr<TileScheduler> scheduler;  // over `devices`, kept across runs (it learns their speeds)
  void load_scene(const PreparedScene& scene);
  std::string device() const;  // the devices' descriptions, "; "-joined
};
std::vector<Engine> make_engines(const std::vector<ConfigSpec>& specs, const std::string& device, bool validation,
                                 const std::string& balance = "guided");

struct StageSeries {
  std::string name;
  std::vector<double> ms;  // one per timed run
  std::uint64_t items = 0;  // per frame (the same every run)
  std::uint64_t bytes = 0;
};

struct DeviceSeries {
  std::string id, device;
  std::vector<double> share, busy_ms, idle_ms;  // one per timed run
  std::uint64_t tiles = 0, bytes_host_device = 0;  // of the last run
};

struct ConfigTimings {
  ConfigSpec spec;
  std::string device;
  std::vector<DeviceSeries> devices;
  std::vector<StageSeries> stages;
  std::vector<double> frame_ms;
  std::uint64_t primary_rays = 0, shadow_rays = 0, reflection_rays = 0;
  std::vector<TraceSlice> trace;  // frames, on the process's clock
  std::vector<TraceTrack> device_tracks;  // per device: its tiles and their passes
  RenderResult last;              // the last timed frame (image kept only when asked)
  std::uint64_t rays() const { return primary_rays + shadow_rays + reflection_rays; }
};

struct RunOptions {
  std::uint32_t runs = 20;
  std::uint32_t warmup = 2;
  bool keep_image = false;
  std::string trace_prefix;  // prepended to slice names (the suite's test name)
  bool load = true;          // false: the engines already hold job.prepared
};

// Loads job.prepared into every engine, then warmup + runs rounds over all engines in turn.
std::vector<ConfigTimings> time_configs(const RenderJob& job, std::vector<Engine>& engines, const RunOptions& options);

nlohmann::json timings_json(const ConfigTimings& t);
// One aligned block per configuration: a row per stage and a frame row.
void print_timings_table(std::FILE* out, const std::vector<ConfigTimings>& all);
// Header once; one row per stage and per frame, prefixed by `test`.
std::string timings_csv_header();
std::string timings_csv_rows(const std::string& test, const std::vector<ConfigTimings>& all);

// Microseconds since the profiler started (the trace's time base).
double trace_clock_us();

}  // namespace raio::app
