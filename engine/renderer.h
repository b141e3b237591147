// One render from start to end, device-neutral: fit the scene (camera, lights, acceleration),
// hand the frame's region to the tile scheduler (every device at once), and gather the image,
// the AOVs and the per-device and per-stage record.
#pragma once
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "backend.h"
#include "pixel_rect.h"
#include "prepared_scene.h"
#include "render_control.h"
#include "render_settings.h"
#include "scene.h"
#include "tile_scheduler.h"

namespace raio {

struct StageStat {
  std::string name;  // raygen, intersect, shade, occlude (fill for F5/F6)
  double ms = 0.0;
  std::uint64_t items = 0;
  std::uint64_t bytes = 0;
};

// The stages in pipeline order: the one list every report (stats, profile, preview) uses.
const std::vector<std::string>& stage_names();
// Passes summed per stage, in stage order; stages with no pass are left out.
std::vector<StageStat> stages_of(const std::vector<PassTime>& passes);

// One device's part of a frame.
struct DeviceStats {
  std::string id;      // "cpu", "vulkan:0": the device list's name for it
  std::string name;    // backend: cpu or vulkan
  std::string device;  // hardware and driver
  std::size_t tiles = 0;
  std::uint64_t pixels = 0;  // pixels of the tiles it rendered
  double share = 0.0;        // fraction of the frame's pixels its film delivered
  double busy_ms = 0.0, idle_ms = 0.0;
  Transfers transfers;  // host <-> device bytes of the frame
  std::vector<StageStat> stages;
  std::vector<PassTime> passes;
  std::vector<TileRecord> log;  // one record per tile, for traces
  bool failed = false;
  std::string error;
};

struct FrameStats {
  std::string backend;  // the devices' backends, "+"-joined: cpu, vulkan, cpu+vulkan
  std::string device;   // every device's description, "; "-joined
  double frame_ms = 0.0;
  std::vector<StageStat> stages;  // in pipeline order, summed over devices
  std::vector<PassTime> passes;   // every pass of every tile, summed per pass name
  std::uint64_t primary_rays = 0;
  std::uint64_t shadow_rays = 0;
  std::uint64_t reflection_rays = 0;
  std::size_t tiles = 0;
  std::uint64_t bytes_host_device = 0;
  std::vector<DeviceStats> devices;
  std::vector<std::string> warnings;  // a device that failed during the frame, and why
  std::uint32_t spp = 0;  // samples per pixel reached (settings.spp unless stopped early)
  std::string stopped;    // why it stopped early: "time limit", "interrupted"; "" when it did not
  double mrays_per_s() const;
};

// Everything fixed before the first frame: reused across frames (profiler, preview).
struct RenderJob {
  RenderSettings settings;
  PreparedScene prepared;
  gpu::Camera camera{};
  std::string camera_name;
  std::size_t triangles = 0;
  std::vector<std::string> notes;  // e.g. "no lights in the file: added a default light"
};

struct RenderResult {
  PixelRect region;  // the pixels of the image rendered (settings.region, or all of it)
  std::uint32_t width = 0;  // of the region
  std::uint32_t height = 0;
  std::vector<glm::vec3> image;     // mean radiance per pixel of the region, row-major from its top
  std::vector<gpu::AovItem> aov;    // means (layout.h); empty unless settings.aov or settings.alpha
  FrameStats stats;
};

// A pixel's AOV means (layout.h) from its film entry (w: camera rays that hit) and AOV sums
// (null: only alpha is wanted) over `samples` samples: normal and albedo over the samples,
// depth and z over the hits (+inf where none hit), alpha the fraction that hit.
gpu::AovItem aov_mean(const glm::vec4& film, const gpu::AovItem* sums, std::uint32_t samples);

// Validates settings, chooses the camera (throws on a bad --camera index), adds the default
// light when the scene has none, builds the acceleration structure.
RenderJob make_render_job(const Scene& scene, const RenderSettings& settings);
// The same over `prepared` = prepare_scene(scene, settings.accel) made before: a front end
// that renders one scene many times (the Python module) builds its acceleration structure once.
RenderJob make_render_job(const Scene& scene, const RenderSettings& settings, PreparedScene prepared);

// Receives the finished image in order: mean radiance and (with settings.aov or .alpha) AOVs for pixels
// first_pixel, first_pixel + 1, ... of the region (row-major from its top), one band of whole
// rows at a time. With a sink, RenderResult holds no image: memory grows with a band (at most
// kSinkBandPixels, or settings.max_tile_pixels when set), not with the frame.
using TileSink = std::function<void(std::size_t first_pixel, std::span<const glm::vec3> radiance,
                                    std::span<const gpu::AovItem> aov)>;
inline constexpr std::size_t kSinkBandPixels = std::size_t(1) << 20;

struct FrameCallbacks {
  std::function<void(double)> progress;  // fraction done, as tiles and sample chunks finish
  // After the devices started a frame (once per band of a region too big for one film): the
  // graphs they run are scheduler.graph(i) (--print-graph).
  std::function<void(const TileScheduler&)> started;
  TileSink sink;  // empty: the image is returned in RenderResult
  // A time limit or a stop request (render_control.h). A render that can stop goes sample
  // pass by sample pass over the whole region; with a sink it keeps the region's mean image
  // (12 bytes a pixel) until the samples are done, so control.sampled comes before the sink.
  // A region cut into bands (too big for a device's film or for the sink's band) gives the
  // first band the time limit's share of its pixels and the others the samples it reached
  // (a stop request after that pass is fixed changes nothing: the pass is still in flight).
  RenderControl control;
};

// Renders settings.region (default: the whole image) over every device of the scheduler at
// once. The devices must already hold job.prepared (Backend::load_scene). A device that fails
// mid-frame is reported in stats.warnings; throws Error when every one fails.
RenderResult render_frame(const RenderJob& job, TileScheduler& devices, const FrameCallbacks& callbacks = {});
// One device.
RenderResult render_frame(const RenderJob& job, Backend& backend,
                          const std::function<void(double)>& progress = {}, const TileSink& sink = {},
                          const RenderControl& control = {});

// The graph a device runs for tiles of at most tile_pixels and a film of film_pixels (0: the
// tile's size), for the scheduler and tests.
RenderGraph graph_for(const RenderJob& job, std::size_t tile_pixels, std::size_t film_pixels = 0);
gpu::FrameParams frame_params(const RenderJob& job);
// The region a job renders: settings.region, or the whole image when it is empty.
PixelRect frame_region(const RenderSettings& s);
// Per-device and summed statistics of scheduler runs (several when a region is cut in bands).
FrameStats frame_stats(const std::vector<RenderRun>& runs, std::size_t region_pixels);

}  // namespace raio
