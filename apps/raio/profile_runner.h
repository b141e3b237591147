// The profiler's measuring loop: backend configurations (backend x thread count), each made
// once and given the scene once, then rendered run by run in turn, so drift of a shared
// machine hits every configuration alike. Summaries go to a table, JSON, CSV and a trace.
#pragma once
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/backend.h"
#include "engine/chrome_trace.h"
#include "engine/renderer.h"

namespace raio::app {

struct ConfigSpec {
  std::string backend;  // cpu or vulkan
  int threads = 0;      // cpu only
  std::string label;    // "cpu-1t", "cpu-2t", "vulkan"
};

// cpu once per thread count, vulkan once (its thread count is the driver's). Throws
// raio::Error("--backend" / "--threads") for unknown names, repeats and counts below 1.
std::vector<ConfigSpec> expand_configs(const std::vector<std::string>& backends, const std::vector<int>& threads);

struct Engine {
  ConfigSpec spec;
  std::unique_ptr<Backend> backend;
};
std::vector<Engine> make_engines(const std::vector<ConfigSpec>& specs, const std::string& device, bool validation);

struct StageSeries {
  std::string name;
  std::vector<double> ms;  // one per timed run
  std::uint64_t items = 0;  // per frame (the same every run)
  std::uint64_t bytes = 0;
};

struct ConfigTimings {
  ConfigSpec spec;
  std::string device;
  std::vector<StageSeries> stages;
  std::vector<double> frame_ms;
  std::uint64_t primary_rays = 0, shadow_rays = 0, reflection_rays = 0;
  std::vector<TraceSlice> trace;  // frames and their passes, on the process's clock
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
