// Progressive accumulation over the renderer's own pieces (graph_for, frame_params,
// Backend::render_tile): one sample per frame into a film that keeps the running sums, with
// fp.spp fixed to the target so sample k uses the same stratum and seed as sample k of
// `raio render --spp TARGET`. After TARGET frames the image equals that render bit for bit
// (same per-pixel sums in the same order, same 1/spp scale); any change restarts at sample 0.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/backend.h"
#include "engine/renderer.h"

namespace raio::view {

struct SampleStats {
  double ms = 0.0;                // wall time of the sample (every tile)
  std::vector<StageStat> stages;  // per stage, summed over tiles, in pipeline order
};

class Progressive {
 public:
  // The job's settings.spp is the target. Call restart() after changing the job or backend.
  void restart(const RenderJob& job, Backend& backend);
  bool converged() const { return samples_ >= target_; }
  std::uint32_t samples() const { return samples_; }
  std::uint32_t target() const { return target_; }
  // Renders the next sample (a no-op once converged).
  SampleStats step(const RenderJob& job, Backend& backend);
  // Mean radiance per pixel so far, row-major from the top (black before the first sample).
  const std::vector<glm::vec3>& mean();

 private:
  RenderGraph graph_;
  std::size_t tile_ = 0;
  std::uint32_t samples_ = 0;
  std::uint32_t target_ = 1;
  std::vector<glm::vec4> film_;  // running sums, the whole image
  std::vector<glm::vec3> mean_;
  bool mean_valid_ = false;
};

}  // namespace raio::view
