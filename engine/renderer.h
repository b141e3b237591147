// One render from start to end, backend-neutral: fit the scene (camera, lights, acceleration),
// split the image into tiles the backend can hold, run the frame graph per tile and sample,
// and gather the image, the AOVs and the per-stage record.
#pragma once
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "backend.h"
#include "prepared_scene.h"
#include "render_settings.h"
#include "scene.h"

namespace raio {

struct StageStat {
  std::string name;  // raygen, intersect, shade, occlude (fill for F5/F6)
  double ms = 0.0;
  std::uint64_t items = 0;
  std::uint64_t bytes = 0;
};

struct FrameStats {
  std::string backend;
  std::string device;
  double frame_ms = 0.0;
  std::vector<StageStat> stages;  // in pipeline order
  std::vector<PassTime> passes;   // every pass of every tile, summed per pass name
  std::uint64_t primary_rays = 0;
  std::uint64_t shadow_rays = 0;
  std::uint64_t reflection_rays = 0;
  std::size_t tiles = 0;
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
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<glm::vec3> image;     // mean radiance per pixel, row-major from the top
  std::vector<gpu::AovItem> aov;    // empty unless settings.aov
  FrameStats stats;
};

// Validates settings, chooses the camera (throws on a bad --camera index), adds the default
// light when the scene has none, builds the acceleration structure.
RenderJob make_render_job(const Scene& scene, const RenderSettings& settings);

// Receives each finished tile in order: its mean radiance and (with settings.aov) AOVs, for
// pixels first_pixel, first_pixel + 1, ... (row-major from the top; a tile need not end on a
// row). With a sink, RenderResult holds no image: memory grows with the tile, not the frame.
using TileSink = std::function<void(std::size_t first_pixel, std::span<const glm::vec3> radiance,
                                    std::span<const gpu::AovItem> aov)>;

// progress(fraction done) is called after each tile and sample chunk; may be empty.
// The backend must already hold job.prepared (Backend::load_scene).
RenderResult render_frame(const RenderJob& job, Backend& backend,
                          const std::function<void(double)>& progress = {}, const TileSink& sink = {});

// The same graph the renderer runs, for --print-graph and the profiler.
RenderGraph graph_for(const RenderJob& job, std::size_t tile_pixels);
gpu::FrameParams frame_params(const RenderJob& job);

}  // namespace raio
