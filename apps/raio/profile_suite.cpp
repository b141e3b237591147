// --suite paper: the paper's Figure 7 as frame-graph configurations. F5/F6 are a fill pass,
// F7 raygen plus a direction shade, F8/F9 the full chain; each runs on every backend
// configuration, interleaved, and is reported with its speed-up against --baseline.
#include <cstdio>

#include "engine/error.h"
#include "profile_stats.h"
#include "profile_modes.h"
#include "scene_source.h"

namespace raio::app {
namespace {

struct SuiteTest {
  const char* id;
  const char* what;
  const char* scene;
  FrameKind kind;
};

const SuiteTest kPaperSuite[] = {
    {"F5", "fill the image by x (one pass)", "paper:f8", FrameKind::fill_x},
    {"F6", "fill the image by y (one pass)", "paper:f8", FrameKind::fill_y},
    {"F7", "ray generation, colour = direction", "paper:f8", FrameKind::ray_direction},
    {"F8", "one triangle, full chain", "paper:f8", FrameKind::render},
    {"F9", "22 triangles, one light, full chain", "paper:f9", FrameKind::render},
};

}  // namespace

ProfileOutput run_paper_suite(const ProfileOptions& o) {
  std::vector<Engine> engines = engines_for(o);
  std::string baseline = o.baseline.empty() ? engines.front().spec.label : o.baseline;
  std::size_t base = engines.size();
  for (std::size_t i = 0; i < engines.size(); ++i)
    if (engines[i].spec.label == baseline) base = i;
  if (base == engines.size()) {
    std::string known;
    for (const auto& e : engines) known += (known.empty() ? "" : ", ") + e.spec.label;
    throw Error("--baseline", "'" + baseline + "' is not one of the configurations (" + known + ")");
  }

  ProfileOutput out;
  out.json = header_json("suite", o);
  out.json["suite"] = "paper";
  out.json["baseline"] = baseline;
  out.csv = timings_csv_header();
  std::vector<std::vector<double>> medians;  // [test][config]
  std::vector<std::string> devices(engines.size());
  for (const SuiteTest& test : kPaperSuite) {
    Scene scene = load_scene_spec(test.scene);
    RenderSettings s = o.settings;
    s.kind = test.kind;
    RenderJob job = make_render_job(scene, s);
    RunOptions ro;
    ro.runs = o.runs;
    ro.warmup = o.warmup;
    ro.trace_prefix = test.id;
    std::vector<ConfigTimings> t = time_configs(job, engines, ro);
    nlohmann::json tj = {{"test", test.id}, {"description", test.what}, {"scene", test.scene}};
    std::vector<double> med;
    for (const auto& c : t) med.push_back(summarize(c.frame_ms).median);
    for (std::size_t i = 0; i < t.size(); ++i) {
      nlohmann::json cj = timings_json(t[i]);
      cj["speedup"] = med[base] / med[i];  // > 1: faster than the baseline
      tj["configs"].push_back(cj);
      devices[i] = t[i].device;
    }
    out.json["tests"].push_back(tj);
    out.csv += timings_csv_rows(test.id, t);
    add_tracks(out.tracks, t);
    medians.push_back(med);
  }
  for (std::size_t i = 0; i < engines.size(); ++i)
    out.json["devices"][engines[i].spec.label] = devices[i];

  if (!o.quiet) {
    std::printf("raio profile --suite paper: %ux%u, %u spp, median of %u runs after %u warm-up, interleaved; "
                "speed-up against %s\n",
                o.settings.width, o.settings.height, o.settings.spp, o.runs, o.warmup, baseline.c_str());
    for (std::size_t i = 0; i < engines.size(); ++i)
      std::printf("  %-8s %s\n", engines[i].spec.label.c_str(), devices[i].c_str());
    std::printf("%-4s %-36s", "test", "");
    for (const auto& e : engines) std::printf(" %12s %7s", (e.spec.label + " ms").c_str(), "x");
    std::printf("\n");
    for (std::size_t k = 0; k < medians.size(); ++k) {
      std::printf("%-4s %-36s", kPaperSuite[k].id, kPaperSuite[k].what);
      for (std::size_t i = 0; i < engines.size(); ++i)
        std::printf(" %12.3f %7.2f", medians[k][i], medians[k][base] / medians[k][i]);
      std::printf("\n");
    }
  }
  return out;
}

}  // namespace raio::app
