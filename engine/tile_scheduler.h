// Deals a frame's tiles over every device at once. The frame region is one queue of
// rectangles; one host thread per device pulls tiles from it, each cut to the size the
// device's measured speed calls for, renders them into the device's own film and, when the
// queue is dry, resolves them to the host film. The tile-size rule lives here and nowhere else.
//
// Balancing (docs/hybrid.md has the measurements behind the default):
//  - guided: one shared queue; a device takes about half its speed-weighted share of what is
//    left (at least its minimum tile, at most its preferred one), so tiles shrink towards the
//    end of the frame; a device slower than the fastest stops taking tiles once its next one
//    would outlast the time all of them together need for what is left, so the last tiles go
//    to the fast device.
//  - slabs: Cycles' work balancer: the region is cut into one band per device in proportion
//    to the speeds measured so far; a device that runs out steals (guided-sized pieces) from
//    the end of the band with the most work left.
// Later render() calls of the same frame (the preview's samples) keep each tile on the device
// that holds its sums; a device that runs out steals whole tiles, uploading their sums first.
//
// Faults: a device whose render, upload or resolve throws is dropped for the rest of the
// scheduler's life; its unresolved tiles go back on the queue and the others finish them.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "backend.h"
#include "frame_plan.h"
#include "pixel_rect.h"

namespace raio {

enum class Balance { guided, slabs };
const char* balance_name(Balance b);
Balance parse_balance(const std::string& text);  // throws Error("--balance", ...)

struct FaultInjection {
  std::string device;           // Backend::id()
  std::size_t after_tiles = 0;  // the render of its tile after this many throws
  bool at_resolve = false;      // instead: its first resolve throws
};

struct SchedulerOptions {
  Balance balance = Balance::guided;
  std::vector<FaultInjection> faults;  // tests: make a device fail on purpose
  // Tests: when nonzero, one thread deals tiles of random sizes to random devices from this
  // seed (the same seed, the same tiles and owners), instead of the devices pulling them.
  std::uint64_t random_deal = 0;
  // Every device's kernels are ready before the first tile is dealt, instead of a compiling
  // device sitting out what the others finish first (set with injected faults, so the device
  // asked to fail is in the frame).
  bool wait_for_ready = false;
};

// One render_tiles call, for traces.
struct TileRecord {
  PixelRect tile;
  std::uint32_t first_sample = 0, samples = 0;
  double start_ms = 0.0;  // since the render() call began
  double ms = 0.0;
  std::vector<PassTime> passes;
};

// A device's part of one render() call.
struct DeviceRun {
  std::string id, name, device;
  std::size_t tiles = 0;
  std::uint64_t pixels = 0;           // pixels of the tiles it rendered
  std::uint64_t resolved_pixels = 0;  // of those, the ones its film delivered
  double busy_ms = 0.0, idle_ms = 0.0;
  Transfers transfers;                // host <-> device bytes of this call
  std::vector<PassTime> passes;       // summed per pass, in graph order
  std::vector<TileRecord> log;
  bool failed = false;
  std::string error;  // why it failed
};

struct RenderRun {
  double ms = 0.0;
  std::vector<DeviceRun> devices;  // one per device given to the scheduler, in order
  std::size_t tiles = 0;
  // A device whose film is the host film failed after adding to it: the host film's sums are
  // not trustworthy (only in calls after the first; a caller accumulating samples restarts).
  bool host_film_damaged = false;
};

struct FrameInput {
  gpu::FrameParams fp{};  // the frame's; tile fields are set per tile
  gpu::Camera camera{};
  HostFilm* host = nullptr;  // region and film; reset to zeros by the caller
  std::size_t max_tile_pixels = 0;  // tests: a cap on every device's tiles (0: none)
  // The graph a device runs, for its tile capacity and the region's film.
  std::function<RenderGraph(std::size_t tile_pixels, std::size_t film_pixels)> graph;
};

class TileScheduler {
 public:
  explicit TileScheduler(std::vector<Backend*> devices, SchedulerOptions options = {});

  std::size_t size() const { return slots_.size(); }
  Backend& device(std::size_t i) const { return *slots_[i].backend; }
  bool failed(std::size_t i) const { return slots_[i].failed; }
  const std::string& error(std::size_t i) const { return slots_[i].error; }
  std::size_t alive() const;

  // The largest tile device i takes in a region of `region_pixels` (its graph's capacity).
  std::size_t tile_capacity(std::size_t i, std::uint32_t light_count, std::size_t region_pixels) const;
  // The largest region whose film every live device holds.
  std::size_t max_region_pixels(std::uint32_t light_count) const;

  // Builds each live device's graph and starts its film. A device that cannot start is dropped
  // (failed, with its error); throws Error when none can.
  void begin(const FrameInput& input);
  const RenderGraph& graph(std::size_t i) const { return slots_[i].graph; }

  // Samples [first_sample, first_sample + samples) of the whole region, resolved into the host
  // film. progress(fraction of this call's work) may come from any device's thread, never two
  // at once. Throws Error naming every device when all of them fail.
  RenderRun render(std::uint32_t first_sample, std::uint32_t samples,
                   const std::function<void(double)>& progress = {});

  // Measured speed of device i, pixel-samples per ms (0 before its first tile).
  double rate(std::size_t i) const { return slots_[i].rate; }

  // A host film kept across frames for the caller (the renderer), so a frame of the same size
  // reuses its memory instead of faulting 16 bytes per pixel in again.
  HostFilm& host_film() { return film_; }

 private:
  struct Slot {
    Backend* backend = nullptr;
    TileLimits limits;
    std::size_t capacity = 1;  // the largest tile it takes this frame (its graph's queues)
    RenderGraph graph;
    double rate = 0.0;
    bool failed = false;
    std::string error;
    std::size_t tiles_done = 0;  // for fault injection, over the scheduler's life
    bool resolve_done = false;
  };
  struct Owned {
    PixelRect tile;
    std::size_t device = 0;
  };
  class Run;

  std::vector<Slot> slots_;
  SchedulerOptions options_;
  FrameInput input_;
  // The tiling of the last render() since begin() and who holds each tile's sums; empty
  // before the first call.
  std::vector<Owned> owned_;
  HostFilm film_;
};

}  // namespace raio
