// Placeholder CPU layout: none yet, every query goes through the shared traversal.
#include "cpu_intersect.h"

namespace raio::cpu {

struct CpuAccelData {};

std::size_t CpuAccel::bytes() const { return 0; }

CpuAccel build_cpu_accel(const PreparedScene&) { return {}; }

void intersect_batch(const CpuAccel&, const gpu::SceneView& scene, const gpu::FrameParams& fp,
                     const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  intersect_batch(scene, fp, rays, hits, n);
}

std::size_t occluded_batch(const CpuAccel&, const gpu::SceneView& scene,
                           const gpu::FrameParams& fp, const gpu::ShadowItem* shadows,
                           std::uint8_t* occluded, std::size_t n) {
  return occluded_batch(scene, fp, shadows, occluded, n);
}

}  // namespace raio::cpu
