#include "render_request.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>

#include "crop_option.h"
#include "engine/camera_override.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "engine/renderer.h"
#include "engine/stats_json.h"
#include "engine/tile_scheduler.h"
#include "render_cache.h"
#include "thread_count.h"

namespace raio::python {
namespace {

void check_request(const RenderRequest& r) {
  // The CLI's names (engine/image_io.h), plus alpha: the CLI's --alpha as an image here.
  const std::vector<std::string>& names = aov_names();
  for (const auto& a : r.aov)
    if (a != "alpha" && std::find(names.begin(), names.end(), a) == names.end())
      throw UsageError("--aov", "unknown AOV '" + a + "' (" + aov_names_text() + ")");  // the CLI's words
  // The CLI's own check of --time-limit (render_command.cpp), word for word.
  if (!std::isfinite(r.time_limit) || r.time_limit < 0.0 || r.time_limit > 1e9)
    throw UsageError("--time-limit", "must be a number of seconds >= 0 (0: none)");
}

bool wants(const RenderRequest& r, const char* aov) { return std::find(r.aov.begin(), r.aov.end(), aov) != r.aov.end(); }

}  // namespace

Rendered render_scene(const Scene& scene, const RenderRequest& request, const std::atomic<bool>& stop,
                      RenderCache& cache) {
  // Validation messages are counted process-wide (the layer's messenger); this render's are
  // the difference, device creation included.
  const std::size_t messages_before = app::validation_messages();
  RenderSettings s = request.settings;
  s.alpha = wants(request, "alpha");
  s.aov = std::any_of(request.aov.begin(), request.aov.end(), [](const std::string& a) { return a != "alpha"; });
  validate(s);
  check_request(request);
  app::BackendRequest backend = request.backend;
  backend.threads = app::thread_count(request.backend.threads);
  if (!request.height_set) {
    s.height = height_for_width(scene, s.camera, s.width);
    validate(s);
  }
  // raio render's crop_region(), once the height is known.
  if (request.crop && request.crop_window) throw Error("--crop", "give --crop or --crop-window, not both");
  if (request.crop) s.region = app::parse_crop(*request.crop, s.width, s.height);
  if (request.crop_window) s.region = app::parse_crop_window(*request.crop_window, s.width, s.height);
  const SchedulerOptions scheduling = app::scheduler_options(request.balance);
  Reuse reuse;
  RenderJob job = cached_job(scene, s, cache, reuse);
  struct GiveBack {  // however the render ends: the job's scene is intact (render_frame reads it)
    RenderJob& job;
    RenderCache& cache;
    ~GiveBack() { give_back_fitted(job, cache); }
  } give_back{job, cache};
  std::string reason;
  std::optional<TileScheduler> scheduler;
  scheduler.emplace(cached_devices(job, backend, cache, reuse, reason), scheduling);
  // A device that failed is not one to render on again: the next render makes new ones.
  auto drop_devices = [&] {
    scheduler.reset();  // it refers to them
    cache.devices = {};
    cache.request.reset();
    cache.loaded.reset();
  };

  Rendered out;
  const PixelRect region = frame_region(s);
  out.width = region.w;
  out.height = region.h;
  const std::size_t pixels = region.pixels();
  out.beauty.resize(pixels * 3);
  if (request.display_image) out.display.resize(pixels * 3);
  std::vector<glm::vec3> shown;
  const bool depth = wants(request, "depth"), z = wants(request, "z"), normal = wants(request, "normal"),
             albedo = wants(request, "albedo"), primid = wants(request, "primid"), alpha = s.alpha;
  if (depth) out.depth.resize(pixels);
  if (z) out.z.resize(pixels);
  if (alpha) out.alpha.resize(pixels);
  if (normal) out.normal.resize(pixels * 3);
  if (albedo) out.albedo.resize(pixels * 3);
  if (primid) out.primid.resize(pixels);

  FrameCallbacks cb;
  // The sink path is the one `raio render` writes its files from: bands of rows in order.
  cb.sink = [&](std::size_t first, std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov) {
    if (request.display_image) {
      // What `raio render -o x.png` writes: the display transform, then the sRGB codes.
      shown.assign(radiance.begin(), radiance.end());
      apply_display_transform(shown, request.display);
      for (std::size_t i = 0; i < shown.size(); ++i)
        for (int k = 0; k < 3; ++k) out.display[(first + i) * 3 + std::size_t(k)] = linear_to_srgb8(shown[i][k]);
    }
    for (std::size_t i = 0; i < radiance.size(); ++i) {
      const std::size_t p = first + i;
      for (int k = 0; k < 3; ++k) out.beauty[p * 3 + k] = radiance[i][k];
      if (aov.empty()) continue;
      const gpu::AovItem& a = aov[i];
      if (depth) out.depth[p] = a.depth;
      if (z) out.z[p] = a.z;
      if (alpha) out.alpha[p] = a.alpha;
      for (int k = 0; k < 3; ++k) {
        if (normal) out.normal[p * 3 + k] = a.normal[k];
        if (albedo) out.albedo[p * 3 + k] = a.albedo[k];
      }
      if (primid) out.primid[p] = a.primid == gpu::RAIO_NO_HIT ? -1 : std::int32_t(a.primid);
    }
  };
  // As in the CLI, the render can always stop (a stop request or a time limit): the same
  // sample sequence, so the same bits.
  cb.control.time_limit_s = request.time_limit;
  cb.control.stop = &stop;
  RenderResult result;
  try {
    result = render_frame(job, *scheduler, cb);
  } catch (...) {
    drop_devices();
    throw;
  }
  if (!result.stats.warnings.empty()) drop_devices();  // one failed mid-frame; the others finished
  const std::size_t messages = app::validation_messages() - messages_before;
  // `raio render --validation`'s failure, with its text.
  if (backend.validation && messages > 0)
    throw Error("--validation", std::to_string(messages) + " Vulkan validation message(s)");

  out.warnings = result.stats.warnings;
  nlohmann::json j = stats_json(job, result);
  j["image"] = {{"width", s.width}, {"height", s.height}};
  j["crop"] = {{"x0", region.x}, {"y0", region.y}, {"x1", region.x + region.w}, {"y1", region.y + region.h}};
  j["reused"] = {{"scene", reuse.scene}, {"devices", reuse.devices}, {"upload", reuse.upload}};
  j["cameras"] = scene.cameras.size();
  j["notes"] = job.notes;
  j["backend_reason"] = reason;
  j["validation"] = backend.validation;
  j["validation_messages"] = messages;
  out.stats = std::move(j);
  return out;
}

}  // namespace raio::python
