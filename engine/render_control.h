// How a render may end before its last sample: a time limit, or a stop request (Ctrl-C). Either
// way the renderer finishes the sample pass in flight over the whole image, so what it returns
// is a complete image of fewer samples per pixel, never a partly rendered one; FrameStats says
// how many samples were reached and why it stopped.
#pragma once
#include <atomic>
#include <functional>

namespace raio {

struct FrameStats;

struct RenderControl {
  // Seconds of rendering (from the first sample); 0: no limit. At least one sample pass is
  // always rendered; after it, a pass starts only when the passes so far say it will end in time.
  double time_limit_s = 0.0;
  // Set (e.g. from a signal handler) to stop after the sample pass in flight.
  const std::atomic<bool>* stop = nullptr;
  // Called once the last sample pass is done, before any tile goes to the sink, with
  // FrameStats' backend, device, frame_ms, spp and stopped filled in (an image writer's
  // metadata: the samples reached, the render time).
  std::function<void(const FrameStats&)> sampled;

  bool can_stop() const { return time_limit_s > 0.0 || stop != nullptr; }
};

}  // namespace raio
