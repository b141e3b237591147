// The CPU intersect and occlude stages over a batch of rays. The plain overloads run the shared
// traversal (kernels/shared/traverse.h), exactly what the GLSL kernels run. The CpuAccel
// overloads run a CPU-only layout built from the same BVH (see cpu_accel.h): same hits,
// faster; they fall back to the shared traversal when the scene has no BVH.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>

#include "engine/prepared_scene.h"
#include "kernels/shared/layout.h"
#include "kernels/shared/scene_access.h"

namespace raio::cpu {

void intersect_batch(const gpu::SceneView& scene, const gpu::FrameParams& fp,
                     const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n);

// occluded[i] = 1 if shadows[i] is blocked; items with tmax <= 0 are skipped (occluded[i] = 0)
// and not counted. Returns the number of shadow rays actually tested.
std::size_t occluded_batch(const gpu::SceneView& scene, const gpu::FrameParams& fp,
                           const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n);

// CPU-only acceleration data derived from a PreparedScene (which must outlive it).
struct CpuAccelData;
struct CpuAccel {
  std::shared_ptr<const CpuAccelData> data;  // null: use the shared traversal
  std::size_t bytes() const;                 // memory it holds beyond the PreparedScene
  int width() const;                         // SIMD width of its nodes (4, 8), 0 when null
};
// width 0 picks the widest the CPU runs (8 with AVX2, else 4); 4 and 8 force one (8 throws
// raio::Error without AVX2). Tests force each to check both paths.
CpuAccel build_cpu_accel(const PreparedScene& scene, int width = 0);
bool cpu_has_avx2();

void intersect_batch(const CpuAccel& accel, const gpu::SceneView& scene,
                     const gpu::FrameParams& fp, const gpu::RayItem* rays, gpu::HitItem* hits,
                     std::size_t n);
std::size_t occluded_batch(const CpuAccel& accel, const gpu::SceneView& scene,
                           const gpu::FrameParams& fp, const gpu::ShadowItem* shadows,
                           std::uint8_t* occluded, std::size_t n);

}  // namespace raio::cpu
