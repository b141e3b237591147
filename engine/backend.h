// What the renderer asks of a backend: take a prepared scene once, then run a compiled frame
// graph over one tile for a range of samples, accumulating into the tile's film, and report
// one timing record per pass. The CPU (cpu/) and Vulkan (engine/vulkan/) backends implement it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "frame_plan.h"
#include "prepared_scene.h"
#include "shared/layout.h"

namespace raio {

// One pass's share of a tile: `ms` is wall-clock time attributed to the pass (Vulkan:
// timestamp deltas; CPU: thread time scaled so the passes sum to the tile's wall time).
struct PassTime {
  std::string pass;   // e.g. "intersect.1"
  std::string stage;  // raygen, intersect, shade, occlude, fill
  double ms = 0.0;
  std::uint64_t items = 0;  // rays (or pixels) the pass processed; occlude: shadow rays tested
  std::uint64_t bytes = 0;  // bytes read and written in wavefront buffers
};

struct TileTarget {
  glm::vec4* film = nullptr;    // tile_pixels entries, radiance summed over samples
  gpu::AovItem* aov = nullptr;  // tile_pixels entries or null
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;    // "cpu" or "vulkan"
  virtual std::string device() const = 0;  // human-readable device and driver
  // Most pixels a tile may hold, from the device's limits (buffer ranges, memory).
  virtual std::size_t max_tile_pixels(std::uint32_t light_count) const = 0;
  virtual void load_scene(const PreparedScene& scene) = 0;
  // fp.sample_index is the first sample; samples run in order. The film is cleared by the
  // caller. Appends one PassTime per pass per call (summed over the samples).
  virtual void render_tile(const RenderGraph& graph, const gpu::FrameParams& fp,
                           std::uint32_t samples, const gpu::Camera& camera, TileTarget target,
                           std::vector<PassTime>& timings) = 0;
};

}  // namespace raio
