#include "renderer.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "camera_setup.h"
#include "error.h"
#include "sky_setup.h"

namespace raio {

double FrameStats::mrays_per_s() const {
  if (frame_ms <= 0.0) return 0.0;
  return double(primary_rays + shadow_rays + reflection_rays) / (frame_ms * 1e3);
}

RenderJob make_render_job(const Scene& scene, const RenderSettings& settings) {
  validate(settings);
  RenderJob job;
  job.settings = settings;
  job.triangles = scene.triangles.size();
  CameraDesc desc;
  if (settings.camera >= 0) {
    if (std::size_t(settings.camera) >= scene.cameras.size())
      throw Error("--camera", std::to_string(settings.camera) + " is out of range: " + scene.source + " has " +
                                  std::to_string(scene.cameras.size()) + " camera(s)");
    desc = scene.cameras[std::size_t(settings.camera)];
  } else if (!scene.cameras.empty()) {
    desc = scene.cameras.front();
  } else {
    desc = auto_frame(scene.bounds);
    job.notes.push_back("no camera in the scene: framed its bounds automatically");
  }
  job.camera_name = desc.name;
  job.camera = make_camera(desc, settings.width, settings.height);
  job.prepared = prepare_scene(scene, settings.accel);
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

RenderGraph graph_for(const RenderJob& job, std::size_t tile_pixels) {
  FramePlanOptions o;
  o.kind = job.settings.kind;
  o.tile_pixels = tile_pixels;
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

namespace {
std::uint32_t bounce_of(const std::string& pass) {
  auto dot = pass.rfind('.');
  if (dot == std::string::npos) return 0;
  return std::uint32_t(std::stoul(pass.substr(dot + 1)));
}
}  // namespace

RenderResult render_frame(const RenderJob& job, Backend& backend, const std::function<void(double)>& progress,
                          const TileSink& sink) {
  const RenderSettings& s = job.settings;
  const std::size_t pixels = std::size_t(s.width) * s.height;
  std::size_t tile = backend.max_tile_pixels(std::uint32_t(job.prepared.lights.size()));
  tile = std::min<std::size_t>(tile, s.max_tile_pixels ? s.max_tile_pixels : (1u << 20));
  tile = std::max<std::size_t>(1, std::min(tile, pixels));
  const RenderGraph graph = graph_for(job, tile);
  gpu::FrameParams fp = frame_params(job);

  RenderResult out;
  out.width = s.width;
  out.height = s.height;
  if (!sink) out.image.assign(pixels, glm::vec3(0.0f));
  if (s.aov && !sink) out.aov.assign(pixels, {});
  std::vector<glm::vec3> mean(sink ? tile : 0);
  std::vector<glm::vec4> film(tile);
  std::vector<gpu::AovItem> aov(s.aov ? tile : 0);

  // Enough calls for a useful progress bar, few enough that per-call overhead stays small.
  const std::size_t tiles = (pixels + tile - 1) / tile;
  const std::uint32_t chunk = std::max<std::uint32_t>(1, std::uint32_t(s.spp * tiles / 64));
  std::map<std::string, PassTime> per_pass;
  std::vector<std::string> pass_order;
  const auto t0 = std::chrono::steady_clock::now();
  double sink_ms = 0.0;
  std::size_t done = 0;
  const std::size_t total = tiles * s.spp;
  for (std::size_t t = 0; t < tiles; ++t) {
    const std::size_t offset = t * tile;
    const std::size_t count = std::min(tile, pixels - offset);
    std::fill(film.begin(), film.end(), glm::vec4(0.0f));
    fp.tile_offset = std::uint32_t(offset);
    fp.tile_pixels = std::uint32_t(count);
    for (std::uint32_t s0 = 0; s0 < s.spp; s0 += chunk) {
      const std::uint32_t n = std::min(chunk, s.spp - s0);
      fp.sample_index = s0;
      std::vector<PassTime> times;
      backend.render_tile(graph, fp, n, job.camera, {film.data(), s.aov ? aov.data() : nullptr}, times);
      for (auto& pt : times) {
        auto [it, fresh] = per_pass.try_emplace(pt.pass, pt);
        if (fresh) {
          pass_order.push_back(pt.pass);
        } else {
          it->second.ms += pt.ms;
          it->second.items += pt.items;
          it->second.bytes += pt.bytes;
        }
      }
      done += n;
      if (progress) progress(double(done) / double(total));
    }
    const float inv = 1.0f / float(s.spp);
    if (sink) {
      for (std::size_t i = 0; i < count; ++i) mean[i] = glm::vec3(film[i]) * inv;
      const auto w0 = std::chrono::steady_clock::now();
      sink(offset, {mean.data(), count}, {aov.data(), s.aov ? count : 0});
      // The frame time is the render's: what the sink spends (writing the image) is not in it.
      sink_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
      continue;
    }
    for (std::size_t i = 0; i < count; ++i) out.image[offset + i] = glm::vec3(film[i]) * inv;
    if (s.aov) std::copy(aov.begin(), aov.begin() + std::ptrdiff_t(count), out.aov.begin() + std::ptrdiff_t(offset));
  }
  const auto t1 = std::chrono::steady_clock::now();

  FrameStats& st = out.stats;
  st.backend = backend.name();
  st.device = backend.device();
  st.frame_ms = std::chrono::duration<double, std::milli>(t1 - t0).count() - sink_ms;
  st.tiles = tiles;
  static const char* kStages[] = {"fill", "raygen", "intersect", "shade", "occlude"};
  for (const char* name : kStages) {
    StageStat ss{name};
    bool any = false;
    for (const auto& p : pass_order) {
      const PassTime& pt = per_pass[p];
      if (pt.stage != name) continue;
      any = true;
      ss.ms += pt.ms;
      ss.items += pt.items;
      ss.bytes += pt.bytes;
      if (pt.stage == "raygen") st.primary_rays += pt.items;
      if (pt.stage == "occlude") st.shadow_rays += pt.items;
      if (pt.stage == "intersect" && bounce_of(pt.pass) > 0) st.reflection_rays += pt.items;
    }
    if (any) st.stages.push_back(ss);
  }
  for (const auto& p : pass_order) st.passes.push_back(per_pass[p]);
  return out;
}

}  // namespace raio
