// --stability: the failure cases of profile/stability_cases.h for each intersection method on
// each backend configuration (thread count changes no result, so only the first CPU one runs).
#include <cstdio>

#include "engine/error.h"
#include "stability_cases.h"
#include "profile_modes.h"

namespace raio::app {
namespace {
const char* method_name(IntersectMethod m) { return intersect_method_name(m); }
}  // namespace

ProfileOutput run_stability(const ProfileOptions& o) {
  if (o.settings.width != o.settings.height) throw Error("--height", "stability cases use a square image (--width)");
  std::vector<Engine> all = engines_for(o);
  std::vector<Engine> engines;
  bool have_cpu = false;
  for (auto& e : all) {
    if (e.spec.backend == "cpu" && have_cpu) continue;
    have_cpu |= e.spec.backend == "cpu";
    engines.push_back(std::move(e));
  }
  const std::vector<StabilityCase> cases = stability_cases(o.settings.width, o.accumulation_spp);
  ProfileOutput out;
  out.json = header_json("stability", o);
  out.csv = "case,method,config,pixels,holes,double_hits,acne,drift\n";
  if (!o.quiet) {
    std::printf("raio profile --stability: %ux%u pixels per case (accumulation: 8x8 at %u spp)\n", o.settings.width,
                o.settings.height, o.accumulation_spp);
    std::printf("%-20s %-11s %-8s %7s %7s %11s %7s %10s\n", "case", "method", "config", "pixels", "holes",
                "double hits", "acne", "drift");
  }
  for (const auto& c : cases) {
    nlohmann::json cj = {{"case", c.name}, {"description", c.description}, {"triangles", c.scene.triangles.size()}};
    for (IntersectMethod m : {IntersectMethod::watertight, IntersectMethod::mt_epsilon}) {
      // The film's float sum does not depend on the method; spare the slowest case a second run.
      if (c.accumulation && m == IntersectMethod::mt_epsilon) continue;
      RenderSettings s = c.settings;
      s.method = m;
      RenderJob job = make_render_job(c.scene, s);
      // Double hits are a property of the test over a ray set, the same for every backend.
      const long long doubles = c.single_layer ? (long long)count_double_hits(job) : -1;
      RenderJob one_job = job;
      one_job.settings.spp = 1;
      for (auto& e : engines) {
        e.load_scene(job.prepared);
        RenderResult r = render_frame(job, *e.scheduler);
        RenderResult one;
        if (c.accumulation) one = render_frame(one_job, *e.scheduler);
        StabilityCounts k = evaluate_stability(c, r, c.accumulation ? &one : nullptr);
        k.double_hits = doubles;
        cj["results"].push_back({{"method", method_name(m)},
                                 {"config", e.spec.label},
                                 {"device", e.device()},
                                 {"pixels", k.pixels},
                                 {"holes", k.holes},
                                 {"double_hits", k.double_hits},
                                 {"acne", k.acne},
                                 {"drift", k.drift}});
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s,%s,%s,%zu,%zu,%lld,%zu,%.6g\n", c.name.c_str(), method_name(m),
                      e.spec.label.c_str(), k.pixels, k.holes, k.double_hits, k.acne, k.drift);
        out.csv += buf;
        if (!o.quiet) {
          const std::string dh = k.double_hits < 0 ? "-" : std::to_string(k.double_hits);
          std::printf("%-20s %-11s %-8s %7zu %7zu %11s %7zu %10.3g\n", c.name.c_str(), method_name(m),
                      e.spec.label.c_str(), k.pixels, k.holes, dh.c_str(), k.acne, k.drift);
        }
      }
    }
    out.json["cases"].push_back(cj);
  }
  for (const auto& e : engines) out.json["devices"][e.spec.label] = e.device();
  return out;
}

}  // namespace raio::app
