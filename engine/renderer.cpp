#include "renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "camera_setup.h"
#include "error.h"
#include "sky_setup.h"
#include "tile_scheduler.h"

namespace raio {

double FrameStats::mrays_per_s() const {
  if (frame_ms <= 0.0) return 0.0;
  return double(primary_rays + shadow_rays + reflection_rays) / (frame_ms * 1e3);
}

namespace {

// The settings and the camera (throws on a bad --camera index before the scene is fitted).
RenderJob job_with_camera(const Scene& scene, const RenderSettings& settings) {
  validate(settings);
  RenderJob job;
  job.settings = settings;
  job.triangles = scene.triangles.size();
  CameraDesc desc;
  if (settings.camera >= 0) {
    if (std::size_t(settings.camera) >= scene.cameras.size())
      throw UsageError("--camera", std::to_string(settings.camera) + " is out of range: " + scene.source + " has " +
                                       std::to_string(scene.cameras.size()) + " camera(s)");
    desc = scene.cameras[std::size_t(settings.camera)];
  } else if (!scene.cameras.empty()) {
    desc = scene.cameras.front();
  } else {
    desc = auto_frame(scene.bounds);
    if (!settings.view.look_at) job.notes.push_back("no camera in the scene: framed its bounds automatically");
  }
  desc = apply_camera_override(desc, settings.view);
  job.camera_name = desc.name;
  job.camera = make_camera(desc, settings.width, settings.height);
  return job;
}

// The fitted scene, with what the settings add to it: the sky and, without lights, one light.
void add_prepared(RenderJob& job, const Scene& scene, PreparedScene prepared) {
  const RenderSettings& settings = job.settings;
  job.prepared = std::move(prepared);
  if (settings.accel == Accel::auto_select) job.notes.push_back("acceleration: " + job.prepared.accel_reason);
  const glm::vec3 env_mean = setup_sky(job.prepared, settings);
  if (settings.ambient_from_environment) {
    job.settings.ambient = env_mean;
    job.notes.push_back("ambient light from the environment's mean: " + std::to_string(env_mean.x) + ", " +
                        std::to_string(env_mean.y) + ", " + std::to_string(env_mean.z));
  }
  if (job.prepared.lights.empty() && settings.kind == FrameKind::render) {
    job.prepared.lights.push_back(default_light(scene.bounds, job.camera));
    job.notes.push_back("no lights in the scene: added a default point light");
  }
  if (job.prepared.lights.size() > gpu::RAIO_MAX_LIGHTS)
    throw Error(scene.source, std::to_string(job.prepared.lights.size()) + " lights; at most " +
                                  std::to_string(gpu::RAIO_MAX_LIGHTS) + " are supported");
}

}  // namespace

RenderJob make_render_job(const Scene& scene, const RenderSettings& settings) {
  RenderJob job = job_with_camera(scene, settings);
  add_prepared(job, scene, prepare_scene(scene, settings.accel));
  return job;
}

RenderJob make_render_job(const Scene& scene, const RenderSettings& settings, PreparedScene prepared) {
  RenderJob job = job_with_camera(scene, settings);
  add_prepared(job, scene, std::move(prepared));
  return job;
}

gpu::FrameParams frame_params(const RenderJob& job) {
  const RenderSettings& s = job.settings;
  gpu::FrameParams fp{};
  fp.width = s.width;
  fp.height = s.height;
  fp.spp = s.spp;
  fp.seed = s.seed;
  fp.max_depth = job.prepared.has_mirrors ? s.depth : 0u;
  fp.light_count = std::uint32_t(job.prepared.lights.size());
  fp.triangle_count = std::uint32_t(job.prepared.triangles.size());
  fp.node_count = std::uint32_t(job.prepared.nodes.size());
  fp.flags = 0;
  if (s.method == IntersectMethod::mt_epsilon) fp.flags |= gpu::RAIO_FLAG_MT_EPSILON;
  if (!job.prepared.normals.empty()) fp.flags |= gpu::RAIO_FLAG_HAS_NORMALS;
  if (job.prepared.uses_bvh) fp.flags |= gpu::RAIO_FLAG_USE_BVH;
  if (s.aov) fp.flags |= gpu::RAIO_FLAG_WRITE_AOV;
  fp.flags |= scene_feature_flags(job.prepared);
  fp.ambient = s.ambient;
  return fp;
}

RenderGraph graph_for(const RenderJob& job, std::size_t tile_pixels, std::size_t film_pixels) {
  FramePlanOptions o;
  o.kind = job.settings.kind;
  o.tile_pixels = tile_pixels;
  o.film_pixels = film_pixels;
  o.light_count = std::uint32_t(job.prepared.lights.size());
  o.bounces = job.prepared.has_mirrors ? job.settings.depth : 0u;
  o.aov = job.settings.aov;
  o.bvh = job.prepared.uses_bvh;
  o.normals = !job.prepared.normals.empty();
  o.triangles = job.prepared.triangles.size();
  o.nodes = job.prepared.nodes.size();
  o.materials = job.prepared.materials.size();
  o.texel_words = job.prepared.textures.words.size();
  o.texture_refs = job.prepared.textures.refs.size();
  o.shading_materials = job.prepared.shading_materials.size();
  o.colors = !job.prepared.colors.empty();
  o.tangents = !job.prepared.tangents.empty();
  o.hit_filter = job.prepared.hit_filter;
  return build_frame_graph(o);
}

gpu::AovItem aov_mean(const glm::vec4& film, const gpu::AovItem* sums, std::uint32_t samples) {
  // As the beauty is scaled: a float multiply by 1/spp.
  const float inv = 1.0f / float(std::max<std::uint32_t>(samples, 1));
  const float hits = film.w;
  gpu::AovItem m{};
  m.depth = m.z = std::numeric_limits<float>::infinity();
  m.primid = gpu::RAIO_NO_HIT;
  m.alpha = hits * inv;
  if (!sums) return m;
  m.normal = sums->normal * inv;
  m.albedo = sums->albedo * inv;
  m.primid = sums->primid;
  if (hits > 0.0f) {
    m.depth = sums->depth / hits;
    m.z = sums->z / hits;
  }
  return m;
}

PixelRect frame_region(const RenderSettings& s) {
  return s.region.empty() ? PixelRect{0, 0, s.width, s.height} : s.region;
}

const std::vector<std::string>& stage_names() {
  static const std::vector<std::string> names = {"fill", "raygen", "intersect", "shade", "occlude"};
  return names;
}

std::vector<StageStat> stages_of(const std::vector<PassTime>& passes) {
  std::vector<StageStat> out;
  for (const std::string& name : stage_names()) {
    StageStat st{name};
    bool any = false;
    for (const PassTime& p : passes) {
      if (p.stage != name) continue;
      any = true;
      st.ms += p.ms;
      st.items += p.items;
      st.bytes += p.bytes;
    }
    if (any) out.push_back(st);
  }
  return out;
}

namespace {

std::uint32_t bounce_of(const std::string& pass) {
  auto dot = pass.rfind('.');
  if (dot == std::string::npos) return 0;
  return std::uint32_t(std::stoul(pass.substr(dot + 1)));
}

// Rows of `region` in bands whose films every device can hold.
std::vector<PixelRect> bands_of(const PixelRect& region, std::size_t max_pixels) {
  if (region.pixels() <= max_pixels) return {region};
  const std::size_t rows = max_pixels / region.w;
  if (rows == 0)
    throw Error("render", "a row of " + std::to_string(region.w) + " pixels is more than a device's film holds (" +
                              std::to_string(max_pixels) + " pixels)");
  std::vector<PixelRect> out;
  for (std::uint32_t y = region.y; y < region.y + region.h; y += std::uint32_t(rows))
    out.push_back({region.x, y, region.w, std::min<std::uint32_t>(std::uint32_t(rows), region.y + region.h - y)});
  return out;
}

}  // namespace

FrameStats frame_stats(const std::vector<RenderRun>& runs, std::size_t region_pixels) {
  FrameStats st;
  if (runs.empty()) return st;
  const std::size_t n = runs.front().devices.size();
  st.devices.resize(n);
  for (const RenderRun& run : runs) {
    st.frame_ms += run.ms;
    st.tiles += run.tiles;
    for (std::size_t d = 0; d < n; ++d) {
      const DeviceRun& r = run.devices[d];
      DeviceStats& ds = st.devices[d];
      ds.id = r.id;
      ds.name = r.name;
      ds.device = r.device;
      ds.tiles += r.tiles;
      ds.pixels += r.pixels;
      ds.share += region_pixels ? double(r.resolved_pixels) / double(region_pixels) : 0.0;
      ds.busy_ms += r.busy_ms;
      ds.idle_ms += r.idle_ms;
      ds.transfers.to_host += r.transfers.to_host;
      ds.transfers.to_device += r.transfers.to_device;
      add_pass_times(ds.passes, r.passes);
      ds.log.insert(ds.log.end(), r.log.begin(), r.log.end());
      ds.failed = ds.failed || r.failed;
      if (!r.error.empty()) ds.error = r.error;
    }
  }
  for (DeviceStats& ds : st.devices) {
    ds.stages = stages_of(ds.passes);
    add_pass_times(st.passes, ds.passes);
    st.bytes_host_device += ds.transfers.total();
    st.backend += (st.backend.empty() ? "" : "+") + ds.name;
    st.device += (st.device.empty() ? "" : "; ") + ds.device;
    if (ds.failed)
      st.warnings.push_back("device " + ds.id + " failed during the frame (" + ds.error +
                            "); the other devices finished its tiles");
  }
  st.stages = stages_of(st.passes);
  for (const PassTime& p : st.passes) {
    if (p.stage == "raygen") st.primary_rays += p.items;
    if (p.stage == "occlude") st.shadow_rays += p.items;
    if (p.stage == "intersect" && bounce_of(p.pass) > 0) st.reflection_rays += p.items;
  }
  return st;
}

RenderResult render_frame(const RenderJob& job, TileScheduler& devices, const FrameCallbacks& cb) {
  const RenderSettings& s = job.settings;
  const PixelRect region = frame_region(s);
  const std::uint32_t lights = std::uint32_t(job.prepared.lights.size());
  RenderResult out;
  out.region = region;
  out.width = region.w;
  out.height = region.h;
  const bool keep = !cb.sink;
  if (keep) out.image.assign(region.pixels(), glm::vec3(0.0f));
  const bool extras = s.aov || s.alpha;  // RenderResult.aov: AOV means, coverage
  if (keep && extras) out.aov.assign(region.pixels(), {});

  const auto t0 = std::chrono::steady_clock::now();
  const RenderControl& control = cb.control;
  const bool stoppable = control.can_stop();
  // A sink takes the image band by band, so the host film (and the band handed over) is kept
  // to a band's size instead of the frame's.
  std::size_t band_pixels = devices.max_region_pixels(lights);
  if (!keep)
    band_pixels = std::min(band_pixels, std::max<std::size_t>(region.w, s.max_tile_pixels ? s.max_tile_pixels : kSinkBandPixels));
  const std::vector<PixelRect> bands = bands_of(region, band_pixels);
  std::vector<RenderRun> runs;
  HostFilm& host = devices.host_film();
  std::vector<glm::vec3> mean;
  // A stoppable render with a sink holds the mean image until the samples are done.
  std::vector<glm::vec3> held(stoppable && !keep ? region.pixels() : 0);
  std::vector<gpu::AovItem> held_aov(stoppable && !keep && extras ? region.pixels() : 0);
  std::vector<gpu::AovItem> mean_aov;
  double sink_ms = 0.0;
  std::size_t done = 0;
  std::uint32_t reached = s.spp;  // the samples every band gets (the first band's, when stoppable)
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const PixelRect& band = bands[b];
    host.reset(band, s.aov);
    FrameInput in;
    in.fp = frame_params(job);
    // A time limit stops at a sample count nobody knows yet: every prefix must be spread evenly.
    if (control.time_limit_s > 0.0) in.fp.flags |= gpu::RAIO_FLAG_PROGRESSIVE;
    in.camera = job.camera;
    in.host = &host;
    in.max_tile_pixels = s.max_tile_pixels;
    in.graph = [&](std::size_t tile, std::size_t film) { return graph_for(job, tile, film); };
    devices.begin(in);
    if (cb.started) cb.started(devices);
    const double before = double(done), whole = double(region.pixels());
    auto progress = [&](double f) {
      if (cb.progress) cb.progress((before + f * double(band.pixels())) / whole);
    };
    if (!stoppable) {
      runs.push_back(devices.render(0, s.spp, progress));
    } else if (b > 0) {
      // The frame's last sample pass is in flight until every band has the first band's samples.
      runs.push_back(devices.render(0, reached, progress));
    } else {
      // Pass by pass: each call renders n whole passes over the band; before each, the
      // latest call's time per pass says how many more fit (calls of about 0.1 s with a time
      // limit, 0.5 s without: each call resolves the band's film, a stop request waits for
      // the call in flight) and whether the next one still ends in time. With a time limit the
      // first call is one pass, to measure; without, up to 4.
      const double limit = control.time_limit_s * double(band.pixels()) / whole;
      const double call_s = limit > 0.0 ? 0.1 : 0.5;
      std::uint32_t first = 0, n = limit > 0.0 ? 1u : std::min<std::uint32_t>(s.spp, 4u);
      double per_pass = 0.0;
      while (first < s.spp) {
        if (first > 0) {
          if (control.stop && control.stop->load(std::memory_order_relaxed)) {
            out.stats.stopped = "interrupted";
            break;
          }
          const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          n = std::min<std::uint32_t>(s.spp - first, std::uint32_t(std::clamp(std::floor(call_s / std::max(per_pass, 1e-9)), 1.0, 1e9)));
          if (limit > 0.0) {
            const double fit = std::floor((limit - elapsed) / std::max(per_pass, 1e-9));
            if (fit < 1.0) {
              out.stats.stopped = "time limit";
              break;
            }
            n = std::min<std::uint32_t>(n, std::uint32_t(std::min(fit, 1e9)));
          }
        }
        const auto c0 = std::chrono::steady_clock::now();
        const std::uint32_t at = first, count = n;
        runs.push_back(devices.render(first, n, [&](double f) {
          // Progress against the time limit when there is one: it usually ends the render.
          double frac = (at + f * count) / double(s.spp);
          if (limit > 0.0)
            frac = std::min(0.999, std::max(frac, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / limit));
          progress(frac);
        }));
        // The latest call's passes: the first also pays one-off costs (Vulkan pipelines).
        per_pass = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count() / n;
        first += n;
      }
      reached = first;
    }
    done += band.pixels();
    // The renderer scales by 1/spp as a float multiply (the preview does the same, so its
    // image after N samples is this one bit for bit).
    const float inv = 1.0f / float(reached);
    const std::size_t at = std::size_t(band.y - region.y) * region.w;
    if (keep || stoppable) {
      std::vector<glm::vec3>& image = keep ? out.image : held;
      std::vector<gpu::AovItem>& aov = keep ? out.aov : held_aov;
      for (std::size_t i = 0; i < band.pixels(); ++i) image[at + i] = glm::vec3(host.sums[i]) * inv;
      if (extras)
        for (std::size_t i = 0; i < band.pixels(); ++i)
          aov[at + i] = aov_mean(host.sums[i], s.aov ? &host.aov[i] : nullptr, reached);
      continue;
    }
    mean.resize(band.pixels());
    for (std::size_t i = 0; i < band.pixels(); ++i) mean[i] = glm::vec3(host.sums[i]) * inv;
    mean_aov.resize(extras ? band.pixels() : 0);
    for (std::size_t i = 0; i < mean_aov.size(); ++i)
      mean_aov[i] = aov_mean(host.sums[i], s.aov ? &host.aov[i] : nullptr, reached);
    const auto w0 = std::chrono::steady_clock::now();
    cb.sink(at, mean, mean_aov);
    // The frame time is the render's: what the sink spends (writing the image) is not in it.
    sink_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
  }
  if (stoppable) {
    const double sampled_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    FrameStats so_far = frame_stats(runs, region.pixels());
    // Every call resolved its band: shares are of all the pixels the calls delivered.
    double delivered = 0.0;
    for (const DeviceStats& d : so_far.devices) delivered += d.share;
    if (delivered > 0.0)
      for (DeviceStats& d : so_far.devices) d.share /= delivered;
    so_far.frame_ms = sampled_ms;
    so_far.spp = reached;
    so_far.stopped = out.stats.stopped;
    if (control.sampled) control.sampled(so_far);
    if (!keep) {
      // The held image to the sink in bands of the usual size.
      const std::size_t rows_pixels = std::max<std::size_t>(1, band_pixels / region.w) * region.w;
      for (std::size_t at = 0; at < held.size(); at += rows_pixels) {
        const std::size_t n = std::min(held.size() - at, rows_pixels);
        cb.sink(at, {held.data() + at, n}, {held_aov.data() + (extras ? at : 0), extras ? n : 0});
      }
    }
    out.stats = so_far;
    out.stats.frame_ms = sampled_ms;
    return out;
  }
  out.stats = frame_stats(runs, region.pixels());
  out.stats.frame_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() - sink_ms;
  out.stats.spp = s.spp;
  return out;
}

RenderResult render_frame(const RenderJob& job, Backend& backend, const std::function<void(double)>& progress,
                          const TileSink& sink, const RenderControl& control) {
  TileScheduler one({&backend});
  FrameCallbacks cb;
  cb.progress = progress;
  cb.sink = sink;
  cb.control = control;
  return render_frame(job, one, cb);
}

}  // namespace raio
