#include "profile_runner.h"

#include <algorithm>
#include <chrono>
#include <set>

#include "backend_choice.h"
#include "engine/device_list.h"
#include "engine/error.h"
#include "profile_stats.h"
#include "engine/render_settings.h"

namespace raio::app {

double trace_clock_us() {
  static const auto origin = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - origin).count();
}

std::vector<ConfigSpec> expand_configs(const std::vector<std::string>& device_lists, const std::vector<int>& threads) {
  if (device_lists.empty()) throw Error("--backend", "no device list given (cpu, vulkan, cpu,vulkan, ...)");
  std::set<int> seen_threads;
  for (int t : threads) {
    validate_threads(t, "--threads", 1);
    if (!seen_threads.insert(t).second) throw Error("--threads", std::to_string(t) + " is given twice");
  }
  std::vector<ConfigSpec> out;
  std::set<std::string> seen;
  for (const auto& text : device_lists) {
    const std::vector<DeviceRequest> list = parse_device_list(text);
    for (const DeviceRequest& r : list)
      if (r.kind == DeviceRequest::Kind::automatic)
        throw Error("--backend", "auto: name the devices to compare (cpu, vulkan, all, ...)");
    if (!seen.insert(text).second) throw Error("--backend", "'" + text + "' is given twice");
    std::string backend;
    bool cpu = false, vulkan = false;
    for (const DeviceRequest& r : list) {
      cpu |= r.kind == DeviceRequest::Kind::cpu || r.kind == DeviceRequest::Kind::all;
      vulkan |= r.kind == DeviceRequest::Kind::vulkan || r.kind == DeviceRequest::Kind::all;
    }
    backend = cpu && vulkan ? "cpu+vulkan" : cpu ? "cpu" : "vulkan";
    if (!has_cpu(list)) {
      out.push_back({text, backend, 0, device_list_label(list, 0)});
      continue;
    }
    if (threads.empty()) throw Error("--threads", "no thread count given");
    for (int t : threads) out.push_back({text, backend, t, device_list_label(list, t)});
  }
  return out;
}

void Engine::load_scene(const PreparedScene& scene) {
  for (auto& d : devices) d->load_scene(scene);
}

std::string Engine::device() const {
  std::string out;
  for (const auto& d : devices) out += (out.empty() ? "" : "; ") + d->device();
  return out;
}

std::vector<Engine> make_engines(const std::vector<ConfigSpec>& specs, const std::string& device, bool validation,
                                 const std::string& balance) {
  std::vector<Engine> out;
  const SchedulerOptions options = scheduler_options(balance);
  for (const auto& s : specs) {
    BackendRequest req;
    req.backend = s.devices;
    req.threads = s.threads;
    req.device = device;
    req.validation = validation;
    Engine e;
    e.spec = s;
    e.devices = make_devices(req).devices;
    std::vector<Backend*> ptrs;
    for (auto& d : e.devices) ptrs.push_back(d.get());
    e.scheduler = std::make_unique<TileScheduler>(ptrs, options);
    out.push_back(std::move(e));
  }
  return out;
}

namespace {

void record(ConfigTimings& t, const RenderResult& r, double start_us, const std::string& prefix, std::uint32_t run) {
  const FrameStats& st = r.stats;
  t.device = st.device;
  t.frame_ms.push_back(st.frame_ms);
  t.primary_rays = st.primary_rays;
  t.shadow_rays = st.shadow_rays;
  t.reflection_rays = st.reflection_rays;
  for (const auto& s : st.stages) {
    auto it = std::find_if(t.stages.begin(), t.stages.end(), [&](const StageSeries& x) { return x.name == s.name; });
    if (it == t.stages.end()) it = t.stages.insert(t.stages.end(), StageSeries{s.name, {}, 0, 0});
    it->ms.push_back(s.ms);
    it->items = s.items;
    it->bytes = s.bytes;
  }
  const std::string name = prefix.empty() ? "frame " + std::to_string(run) : prefix + " frame " + std::to_string(run);
  t.trace.push_back({name, "frame", start_us, st.frame_ms * 1e3, {{"rays", t.rays()}, {"tiles", st.tiles}}});
  t.devices.resize(st.devices.size());
  t.device_tracks.resize(st.devices.size());
  for (std::size_t d = 0; d < st.devices.size(); ++d) {
    const DeviceStats& ds = st.devices[d];
    DeviceSeries& dv = t.devices[d];
    dv.id = ds.id;
    dv.device = ds.device;
    dv.share.push_back(ds.share);
    dv.busy_ms.push_back(ds.busy_ms);
    dv.idle_ms.push_back(ds.idle_ms);
    dv.tiles = ds.tiles;
    dv.bytes_host_device = ds.transfers.total();
    // One slice per tile on the device's track, its passes laid back to back inside it (a
    // tile's passes are measured as durations: Vulkan timestamps, CPU thread-time shares).
    TraceTrack& track = t.device_tracks[d];
    track.name = t.spec.label + ": " + ds.id;
    for (const TileRecord& tile : ds.log) {
      const double at = start_us + tile.start_ms * 1e3;
      track.slices.push_back({(prefix.empty() ? "" : prefix + " ") + "tile " + tile.tile.text(), "tile", at, tile.ms * 1e3,
                              {{"pixels", tile.tile.pixels()}, {"samples", tile.samples}, {"frame", run}}});
      double pass_sum = 0.0;
      for (const PassTime& p : tile.passes) pass_sum += p.ms;
      const double scale = pass_sum > tile.ms && pass_sum > 0.0 ? tile.ms / pass_sum : 1.0;
      double p_at = at;
      for (const PassTime& p : tile.passes) {
        track.slices.push_back({p.pass, p.stage, p_at, p.ms * scale * 1e3, {{"items", p.items}, {"bytes", p.bytes}}});
        p_at += p.ms * scale * 1e3;
      }
    }
  }
}

}  // namespace

std::vector<ConfigTimings> time_configs(const RenderJob& job, std::vector<Engine>& engines, const RunOptions& o) {
  std::vector<ConfigTimings> out(engines.size());
  for (std::size_t i = 0; i < engines.size(); ++i) {
    out[i].spec = engines[i].spec;
    if (o.load) engines[i].load_scene(job.prepared);
  }
  for (std::uint32_t run = 0; run < o.warmup + o.runs; ++run) {
    for (std::size_t i = 0; i < engines.size(); ++i) {
      const double start = trace_clock_us();
      RenderResult r = render_frame(job, *engines[i].scheduler);
      if (run < o.warmup) continue;
      record(out[i], r, start, o.trace_prefix, run - o.warmup);
      if (run + 1 == o.warmup + o.runs) {
        out[i].last.stats = r.stats;
        out[i].last.width = r.width;
        out[i].last.height = r.height;
        if (o.keep_image) out[i].last.image = std::move(r.image);
      }
    }
  }
  return out;
}

namespace {
nlohmann::json summary_json(const Summary& s) {
  return {{"mean_ms", s.mean}, {"median_ms", s.median}, {"stddev_ms", s.stddev}, {"min_ms", s.min}, {"max_ms", s.max}};
}
double rate(std::uint64_t items, double ms) { return ms > 0.0 ? double(items) / (ms * 1e3) : 0.0; }
}  // namespace

nlohmann::json timings_json(const ConfigTimings& t) {
  nlohmann::json j;
  j["label"] = t.spec.label;
  j["backend"] = t.spec.backend;
  j["devices_list"] = t.spec.devices;
  j["threads"] = t.spec.threads;
  j["device"] = t.device;
  j["runs"] = t.frame_ms.size();
  nlohmann::json stages = nlohmann::json::array();
  double stage_sum = 0.0;
  for (const auto& s : t.stages) {
    const Summary m = summarize(s.ms);
    nlohmann::json sj = summary_json(m);
    sj["name"] = s.name;
    sj["items"] = s.items;
    sj["bytes"] = s.bytes;
    sj["mrays_per_s"] = rate(s.items, m.median);
    stages.push_back(sj);
    stage_sum += m.mean;
  }
  j["stages"] = stages;
  const Summary f = summarize(t.frame_ms);
  nlohmann::json fj = summary_json(f);
  fj["rays"] = {{"primary", t.primary_rays}, {"shadow", t.shadow_rays}, {"reflection", t.reflection_rays}, {"total", t.rays()}};
  fj["mrays_per_s"] = rate(t.rays(), f.median);
  fj["stage_sum_mean_ms"] = stage_sum;
  j["frame"] = fj;
  j["samples_ms"] = t.frame_ms;
  nlohmann::json devices = nlohmann::json::array();
  for (const DeviceSeries& d : t.devices)
    devices.push_back({{"name", d.id},
                       {"device", d.device},
                       {"share_median", summarize(d.share).median},
                       {"busy_ms_median", summarize(d.busy_ms).median},
                       {"idle_ms_median", summarize(d.idle_ms).median},
                       {"tiles", d.tiles},
                       {"bytes_host_device", d.bytes_host_device}});
  j["devices"] = devices;
  return j;
}

void print_timings_table(std::FILE* out, const std::vector<ConfigTimings>& all) {
  std::fprintf(out, "%-16s %-10s %9s %9s %8s %9s %9s %11s %9s %10s\n", "config", "stage", "mean ms", "median ms",
               "stddev", "min ms", "max ms", "items", "Mrays/s", "MB moved");
  for (const auto& t : all) {
    for (const auto& s : t.stages) {
      const Summary m = summarize(s.ms);
      std::fprintf(out, "%-16s %-10s %9.3f %9.3f %8.3f %9.3f %9.3f %11llu %9.2f %10.2f\n", t.spec.label.c_str(),
                   s.name.c_str(), m.mean, m.median, m.stddev, m.min, m.max, (unsigned long long)s.items,
                   rate(s.items, m.median), double(s.bytes) / 1e6);
    }
    const Summary f = summarize(t.frame_ms);
    std::uint64_t bytes = 0;
    for (const auto& s : t.stages) bytes += s.bytes;
    std::fprintf(out, "%-16s %-10s %9.3f %9.3f %8.3f %9.3f %9.3f %11llu %9.2f %10.2f\n", t.spec.label.c_str(), "FRAME",
                 f.mean, f.median, f.stddev, f.min, f.max, (unsigned long long)t.rays(), rate(t.rays(), f.median),
                 double(bytes) / 1e6);
    if (t.devices.size() > 1)
      for (const DeviceSeries& d : t.devices)
        std::fprintf(out, "%-16s %-10s share %5.1f%%  busy %9.3f ms  idle %8.3f ms (medians)  %llu tiles\n",
                     t.spec.label.c_str(), d.id.c_str(), 100.0 * summarize(d.share).median, summarize(d.busy_ms).median,
                     summarize(d.idle_ms).median, (unsigned long long)d.tiles);
  }
}

std::string timings_csv_header() {
  return "test,config,backend,threads,stage,mean_ms,median_ms,stddev_ms,min_ms,max_ms,items,mrays_per_s,bytes\n";
}

std::string timings_csv_rows(const std::string& test, const std::vector<ConfigTimings>& all) {
  std::string out;
  char buf[512];
  auto row = [&](const ConfigTimings& t, const std::string& stage, const std::vector<double>& ms, std::uint64_t items,
                 std::uint64_t bytes) {
    const Summary m = summarize(ms);
    std::snprintf(buf, sizeof buf, "%s,%s,%s,%d,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%llu,%.6f,%llu\n", test.c_str(),
                  t.spec.label.c_str(), t.spec.backend.c_str(), t.spec.threads, stage.c_str(), m.mean, m.median,
                  m.stddev, m.min, m.max, (unsigned long long)items, rate(items, m.median), (unsigned long long)bytes);
    out += buf;
  };
  for (const auto& t : all) {
    std::uint64_t bytes = 0;
    for (const auto& s : t.stages) {
      row(t, s.name, s.ms, s.items, s.bytes);
      bytes += s.bytes;
    }
    row(t, "frame", t.frame_ms, t.rays(), bytes);
  }
  return out;
}

}  // namespace raio::app
