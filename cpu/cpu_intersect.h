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

// The traversal's and shading's view of a prepared scene (absent arrays as null).
gpu::SceneView scene_view(const PreparedScene& p);

void intersect_batch(const gpu::SceneView& scene, const gpu::FrameParams& fp,
                     const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n);

// occluded[i] = 1 if shadows[i] is blocked; items with tmax <= 0 are skipped (occluded[i] = 0)
// and not counted. Returns the number of shadow rays actually tested. The CpuAccel overload
// reads the items as the renderer's slots (slot = ray * fp.light_count + light) and makes its
// packets of one light's slots; any order gives the same answers.
std::size_t occluded_batch(const gpu::SceneView& scene, const gpu::FrameParams& fp,
                           const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n);

// CPU-only acceleration data derived from a PreparedScene (which must outlive it).
struct CpuAccelData;
struct CpuAccel {
  std::shared_ptr<const CpuAccelData> data;  // null: use the shared traversal
  std::size_t bytes() const;                 // memory it holds beyond the PreparedScene
  int width() const;                         // rays per SIMD test (4, 8, 16), 0 when null
};
// width 0 picks the widest the CPU runs: 16 (AVX-512: 16-ray packets over 8-wide nodes), 8
// (AVX2: 8-wide nodes and packets), else 4 (SSE2, 4-wide nodes); 4, 8 and 16 force one (raio::Error
// where the CPU lacks it). Tests force each to check every path.
CpuAccel build_cpu_accel(const PreparedScene& scene, int width = 0);
bool cpu_has_avx2();
bool cpu_has_avx512();

void intersect_batch(const CpuAccel& accel, const gpu::SceneView& scene,
                     const gpu::FrameParams& fp, const gpu::RayItem* rays, gpu::HitItem* hits,
                     std::size_t n);
std::size_t occluded_batch(const CpuAccel& accel, const gpu::SceneView& scene,
                           const gpu::FrameParams& fp, const gpu::ShadowItem* shadows,
                           std::uint8_t* occluded, std::size_t n);

}  // namespace raio::cpu
