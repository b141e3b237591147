// What the scheduler asks of a device: take a prepared scene once; per frame, start a film
// for the frame's region in the device's own memory (begin_frame), add samples of tiles to it
// (render_tiles, any number of calls, any tiles inside the region), and copy the finished
// tiles' pixels to the host once (resolve). Accumulation over samples never leaves the device.
// The CPU (cpu/) and Vulkan (engine/vulkan/) backends implement it.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "frame_plan.h"
#include "pixel_rect.h"
#include "prepared_scene.h"
#include "shared/layout.h"

namespace raio {

// One pass's share of a render_tiles call: `ms` is wall-clock time attributed to the pass
// (Vulkan: timestamp deltas; CPU: thread time scaled so the passes sum to the call's wall time).
struct PassTime {
  std::string pass;   // e.g. "intersect.1"
  std::string stage;  // raygen, intersect, shade, occlude, fill
  double ms = 0.0;
  std::uint64_t items = 0;  // rays (or pixels) the pass processed; occlude: shadow rays tested
  std::uint64_t bytes = 0;  // bytes read and written in wavefront buffers
};

// Sums `add` into `into` pass by pass, matched by name; passes new to `into` keep their
// (graph) order at its end.
inline void add_pass_times(std::vector<PassTime>& into, const std::vector<PassTime>& add) {
  for (const PassTime& p : add) {
    auto it = std::find_if(into.begin(), into.end(), [&](const PassTime& q) { return q.pass == p.pass; });
    if (it == into.end()) {
      into.push_back(p);
      continue;
    }
    it->ms += p.ms;
    it->items += p.items;
    it->bytes += p.bytes;
  }
}

// How big a tile a device takes. The scheduler alone turns these into tile sizes.
struct TileLimits {
  std::size_t max_pixels = 0;        // hard: buffer ranges, memory (the graph's queue capacity)
  std::size_t preferred_pixels = 0;  // a tile this big runs at the device's full speed
  std::size_t min_pixels = 0;        // smaller tiles cost more in overhead than they balance
  std::size_t max_film_pixels = 0;   // the largest frame region whose film the device holds
};

// Bytes that crossed between host and device memory, since the device was made.
struct Transfers {
  std::uint64_t to_host = 0;    // film and AOV resolves, counter and timestamp readbacks
  std::uint64_t to_device = 0;  // film uploads (a tile moving between devices), camera, scene
  std::uint64_t total() const { return to_host + to_device; }
};

struct FrameSetup {
  const RenderGraph* graph = nullptr;  // compiled for this device's tiles and the region's film
  gpu::FrameParams fp{};               // the frame's; tile fields are set per tile
  gpu::Camera camera{};
  // The region and its host film: resolve() writes it, upload() reads it. Zero at begin_frame.
  HostFilm* host = nullptr;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;    // "cpu" or "vulkan"
  virtual std::string id() const { return name(); }  // unique in a device list: "cpu", "vulkan:0"
  virtual std::string device() const = 0;  // human-readable device and driver
  virtual TileLimits tile_limits(std::uint32_t light_count) const = 0;
  // True when the device's film is the host film itself (resolve and upload are no-ops).
  virtual bool film_in_host_memory() const { return false; }
  virtual void load_scene(const PreparedScene& scene) = 0;
  // False while the device is still getting ready for the frame begun last (compiling its
  // kernels): render_tiles would wait, so the scheduler gives its tiles to the others meanwhile.
  virtual bool ready() const { return true; }

  // A film of zeros for setup.host->region on the device; the graph and parameters hold
  // until the next begin_frame.
  virtual void begin_frame(const FrameSetup& setup) = 0;
  // Adds samples [first_sample, first_sample + samples) of every tile to the device's film, in
  // sample order. AOVs are written with sample 0. on_work(pixel_samples) reports progress as it
  // goes (may be empty; called from the calling thread). Appends one PassTime per pass.
  virtual void render_tiles(std::span<const PixelRect> tiles, std::uint32_t first_sample, std::uint32_t samples,
                            std::vector<PassTime>& timings,
                            const std::function<void(std::uint64_t)>& on_work = {}) = 0;
  // Copies the tiles' sums (and AOVs) from the device's film into the host film.
  virtual void resolve(std::span<const PixelRect> tiles) = 0;
  // Copies the tiles' sums from the host film into the device's film (a tile that another
  // device accumulated so far continues here).
  virtual void upload(std::span<const PixelRect> tiles) = 0;
  virtual Transfers transfers() const = 0;
};

}  // namespace raio
