// Progressive accumulation through the renderer's own scheduler: one sample per displayed
// frame over the whole image, each device adding it to the tiles whose sums its own film
// holds (tiles stay on their device from sample to sample; a device that runs out takes whole
// tiles from another, uploading their sums first). Every displayed frame resolves each pixel to
// the host once. fp.spp is the target, so sample k uses the same stratum and seed as sample k
// of `raio render --spp TARGET`; after TARGET frames the image equals that render bit for bit
// (same per-pixel sums in the same order, same 1/spp scale). Any change restarts at sample 0.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/renderer.h"
#include "engine/tile_scheduler.h"

namespace raio::view {

struct SampleStats {
  double ms = 0.0;                // wall time of the sample (every tile, every device)
  std::vector<StageStat> stages;  // per stage, summed over tiles and devices, in pipeline order
  std::vector<DeviceStats> devices;  // each device's share of the sample
};

class Progressive {
 public:
  // The job's settings.spp is the target. Call restart() after changing the job or devices.
  void restart(const RenderJob& job, TileScheduler& devices);
  bool converged() const { return samples_ >= target_; }
  std::uint32_t samples() const { return samples_; }
  std::uint32_t target() const { return target_; }
  // Renders the next sample (a no-op once converged).
  SampleStats step(const RenderJob& job, TileScheduler& devices);
  // Mean radiance per pixel so far, row-major from the top (black before the first sample).
  const std::vector<glm::vec3>& mean();

 private:
  HostFilm film_;  // running sums of the whole image, resolved once per displayed frame
  std::uint32_t samples_ = 0;
  std::uint32_t target_ = 1;
  std::vector<glm::vec3> mean_;
  bool mean_valid_ = false;
};

}  // namespace raio::view
