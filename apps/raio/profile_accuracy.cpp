// --accuracy: what each setting buys. A reference (the mean of two independent-seed renders
// at --reference-spp, watertight, on the fastest CPU configuration; their disagreement bounds
// its own noise), then a grid of spp x method x accel x backend, each timed (median) and
// compared with the reference. The Pareto front marks settings no other beats in both.
#include <algorithm>
#include <cstdio>

#include "engine/error.h"
#include "profile_stats.h"
#include "profile_modes.h"
#include "scene_source.h"

namespace raio::app {
namespace {

const char* method_name(IntersectMethod m) { return intersect_method_name(m); }

std::vector<glm::vec3> render_image(RenderJob& job, Engine& engine, std::uint32_t spp, std::uint32_t seed) {
  job.settings.spp = spp;
  job.settings.seed = seed;
  return render_frame(job, *engine.scheduler).image;
}

struct Point {
  std::uint32_t spp;
  IntersectMethod method;
  bool bvh;
  std::string config;
  double median_ms;
  ImageError err;
  bool pareto = false;
};

}  // namespace

ProfileOutput run_accuracy(const ProfileOptions& o) {
  Scene scene = load_scene_spec(o.scene);
  std::vector<Engine> engines = engines_for(o);
  RenderSettings s = o.settings;
  s.method = IntersectMethod::watertight;
  s.accel = Accel::auto_select;
  ProfileOutput out;

  // Reference on the CPU configuration with the most threads (or the first one).
  std::size_t ref_engine = 0;
  for (std::size_t i = 0; i < engines.size(); ++i)
    if (engines[i].spec.backend == "cpu" && (engines[ref_engine].spec.backend != "cpu" ||
                                             engines[i].spec.threads > engines[ref_engine].spec.threads))
      ref_engine = i;
  RenderJob ref_job = make_render_job(scene, s);
  engines[ref_engine].load_scene(ref_job.prepared);
  const std::vector<glm::vec3> r1 = render_image(ref_job, engines[ref_engine], o.reference_spp, 1001);
  const std::vector<glm::vec3> r2 = render_image(ref_job, engines[ref_engine], o.reference_spp, 2002);
  std::vector<glm::vec3> ref(r1.size());
  for (std::size_t i = 0; i < ref.size(); ++i) ref[i] = 0.5f * (r1[i] + r2[i]);
  const ImageError ref_pair = image_error(r1, r2, o.threshold);
  const ImageError ref_self = image_error(ref, ref, o.threshold);
  // The mean of two has half the variance of each; r1 - r2 has twice: sd(mean) = rmse(r1, r2) / 2.
  const double ref_noise = ref_pair.rmse / 2.0;

  std::vector<Point> points;
  std::vector<std::string> notes;
  std::vector<Accel> accels{Accel::list, Accel::bvh};
  for (Accel accel : accels) {
    if (accel == Accel::list && scene.triangles.size() > o.list_max) {
      notes.push_back("list method skipped: " + std::to_string(scene.triangles.size()) + " triangles > --list-max " +
                      std::to_string(o.list_max));
      continue;
    }
    RenderSettings a = s;
    a.accel = accel;
    RenderJob job = make_render_job(scene, a);
    for (auto& e : engines) e.load_scene(job.prepared);
    for (std::uint32_t spp : o.spp_list)
      for (IntersectMethod m : {IntersectMethod::watertight, IntersectMethod::mt_epsilon}) {
        job.settings.spp = spp;
        job.settings.method = m;
        job.settings.seed = 7;
        RunOptions ro;
        ro.runs = o.runs;
        ro.warmup = std::min<std::uint32_t>(o.warmup, 1);
        ro.keep_image = true;
        ro.load = false;
        char prefix[64];
        std::snprintf(prefix, sizeof prefix, "%s %s %uspp", accel == Accel::bvh ? "bvh" : "list", method_name(m), spp);
        ro.trace_prefix = prefix;
        std::vector<ConfigTimings> t = time_configs(job, engines, ro);
        for (const auto& c : t)
          points.push_back({spp, m, accel == Accel::bvh, c.spec.label, summarize(c.frame_ms).median,
                            image_error(c.last.image, ref, o.threshold)});
        add_tracks(out.tracks, t);
      }
  }
  std::vector<double> x, y;
  for (const auto& p : points) {
    x.push_back(p.median_ms);
    y.push_back(p.err.rmse);
  }
  for (std::size_t i : pareto_front(x, y)) points[i].pareto = true;

  out.json = header_json("accuracy", o);
  out.json["scene"] = o.scene;
  out.json["triangles"] = scene.triangles.size();
  out.json["threshold_levels"] = o.threshold;
  out.json["reference"] = {{"spp", o.reference_spp},
                           {"method", "watertight"},
                           {"accel", ref_job.prepared.uses_bvh ? "bvh" : "list"},
                           {"config", engines[ref_engine].spec.label},
                           {"seeds", {1001, 2002}},
                           {"rmse_between_seeds", ref_pair.rmse},
                           {"share_over_between_seeds", ref_pair.share_over},
                           {"noise_rmse", ref_noise},
                           {"rmse_self", ref_self.rmse}};
  out.json["notes"] = notes;
  out.csv = "spp,method,accel,config,median_ms,rmse,share_over,pareto\n";
  for (const auto& p : points) {
    out.json["points"].push_back({{"spp", p.spp},
                                  {"method", method_name(p.method)},
                                  {"accel", p.bvh ? "bvh" : "list"},
                                  {"config", p.config},
                                  {"median_ms", p.median_ms},
                                  {"rmse", p.err.rmse},
                                  {"share_over", p.err.share_over},
                                  {"pareto", p.pareto}});
    char buf[256];
    std::snprintf(buf, sizeof buf, "%u,%s,%s,%s,%.6f,%.8f,%.6f,%d\n", p.spp, method_name(p.method), p.bvh ? "bvh" : "list",
                  p.config.c_str(), p.median_ms, p.err.rmse, p.err.share_over, int(p.pareto));
    out.csv += buf;
  }
  for (const auto& e : engines) out.json["devices"][e.spec.label] = e.device();

  if (!o.quiet) {
    std::printf("raio profile --accuracy: %s, %zu triangles, %ux%u, median of %u runs\n", o.scene.c_str(),
                scene.triangles.size(), o.settings.width, o.settings.height, o.runs);
    std::printf("reference: mean of 2 x %u spp (seeds 1001, 2002), watertight, %s, on %s; the two differ by RMSE %.3g "
                "(%.2f%% pixels > %g levels): reference noise ~%.3g; reference vs itself %.3g\n",
                o.reference_spp, ref_job.prepared.uses_bvh ? "bvh" : "list", engines[ref_engine].spec.label.c_str(),
                ref_pair.rmse, 100.0 * ref_pair.share_over, o.threshold, ref_noise, ref_self.rmse);
    for (const auto& n : notes) std::printf("note: %s\n", n.c_str());
    std::printf("%5s %-11s %-5s %-8s %11s %11s %9s %s\n", "spp", "method", "accel", "config", "median ms", "RMSE",
                "% off", "pareto");
    for (const auto& p : points)
      std::printf("%5u %-11s %-5s %-8s %11.3f %11.5f %9.2f %s\n", p.spp, method_name(p.method), p.bvh ? "bvh" : "list",
                  p.config.c_str(), p.median_ms, p.err.rmse, 100.0 * p.err.share_over, p.pareto ? "*" : "");
  }
  return out;
}

}  // namespace raio::app
