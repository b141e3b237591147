#include "progressive.h"

#include <algorithm>
#include <chrono>

namespace raio::view {

void Progressive::restart(const RenderJob& job, Backend& backend) {
  const RenderSettings& s = job.settings;
  const std::size_t pixels = std::size_t(s.width) * s.height;
  // The renderer's tile rule, so tiles (and the graph's buffer sizes) match `raio render`.
  std::size_t tile = backend.max_tile_pixels(std::uint32_t(job.prepared.lights.size()));
  tile = std::min<std::size_t>(tile, s.max_tile_pixels ? s.max_tile_pixels : (1u << 20));
  tile_ = std::max<std::size_t>(1, std::min(tile, pixels));
  graph_ = graph_for(job, tile_);
  target_ = s.spp;
  samples_ = 0;
  film_.assign(pixels, glm::vec4(0.0f));
  mean_.assign(pixels, glm::vec3(0.0f));
  mean_valid_ = true;
}

SampleStats Progressive::step(const RenderJob& job, Backend& backend) {
  SampleStats out;
  if (converged()) return out;
  const std::size_t pixels = film_.size();
  gpu::FrameParams fp = frame_params(job);
  fp.sample_index = samples_;
  std::vector<PassTime> times;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t offset = 0; offset < pixels; offset += tile_) {
    fp.tile_offset = std::uint32_t(offset);
    fp.tile_pixels = std::uint32_t(std::min(tile_, pixels - offset));
    // Both backends add this sample into the film they are given: the running sums.
    backend.render_tile(graph_, fp, 1, job.camera, {film_.data() + offset, nullptr}, times);
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ++samples_;
  mean_valid_ = false;
  for (const char* name : {"fill", "raygen", "intersect", "shade", "occlude"}) {
    StageStat st{name};
    bool any = false;
    for (const auto& t : times)
      if (t.stage == name) {
        any = true;
        st.ms += t.ms;
        st.items += t.items;
        st.bytes += t.bytes;
      }
    if (any) out.stages.push_back(st);
  }
  return out;
}

const std::vector<glm::vec3>& Progressive::mean() {
  if (!mean_valid_) {
    // The renderer scales by 1/spp as a float multiply; doing the same keeps the bits equal.
    const float inv = 1.0f / float(std::max<std::uint32_t>(samples_, 1));
    for (std::size_t i = 0; i < film_.size(); ++i) mean_[i] = glm::vec3(film_[i]) * inv;
    mean_valid_ = true;
  }
  return mean_;
}

}  // namespace raio::view
