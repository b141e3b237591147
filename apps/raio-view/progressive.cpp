#include "progressive.h"

#include <algorithm>

namespace raio::view {

void Progressive::restart(const RenderJob& job, TileScheduler& devices) {
  const RenderSettings& s = job.settings;
  film_.reset({0, 0, s.width, s.height}, false);
  FrameInput in;
  in.fp = frame_params(job);
  // No AOVs in the preview: the flag would make sample 0 write them on the devices.
  in.fp.flags &= ~gpu::RAIO_FLAG_WRITE_AOV;
  in.camera = job.camera;
  in.host = &film_;
  in.max_tile_pixels = s.max_tile_pixels;
  RenderJob j = job;
  j.settings.aov = false;
  in.graph = [j](std::size_t tile, std::size_t film) { return graph_for(j, tile, film); };
  devices.begin(in);
  target_ = s.spp;
  samples_ = 0;
  mean_.assign(film_.sums.size(), glm::vec3(0.0f));
  mean_valid_ = true;
}

SampleStats Progressive::step(const RenderJob& job, TileScheduler& devices) {
  SampleStats out;
  if (converged()) return out;
  const RenderRun run = devices.render(samples_, 1);
  if (run.host_film_damaged) {
    // A device working in the host film failed halfway through adding this sample.
    restart(job, devices);
    return out;
  }
  ++samples_;
  mean_valid_ = false;
  const FrameStats st = frame_stats({run}, film_.sums.size());
  out.ms = run.ms;
  out.stages = st.stages;
  out.devices = st.devices;
  return out;
}

const std::vector<glm::vec3>& Progressive::mean() {
  if (!mean_valid_) {
    // The renderer scales by 1/spp as a float multiply; doing the same keeps the bits equal.
    const float inv = 1.0f / float(std::max<std::uint32_t>(samples_, 1));
    for (std::size_t i = 0; i < film_.sums.size(); ++i) mean_[i] = glm::vec3(film_.sums[i]) * inv;
    mean_valid_ = true;
  }
  return mean_;
}

}  // namespace raio::view
