// The CPU-only acceleration layout (private to cpu/cpu_accel*.cpp): W-wide nodes collapsed from
// the binary BVH (W = 4 for SSE2, 8 for AVX2 and AVX-512) and leaf triangles copied into SoA
// groups of W for the SIMD watertight test.
#pragma once
#include <cstdint>
#include <vector>

#include "cpu_intersect.h"

namespace raio::cpu {

// A child word: interior child = node index; leaf = kLeafBit | groups << kGroupShift | first.
inline constexpr std::uint32_t kLeafBit = 0x80000000u;
inline constexpr std::uint32_t kGroupShift = 27;
inline constexpr std::uint32_t kFirstMask = (1u << kGroupShift) - 1u;
inline constexpr std::uint32_t kNoPrim = 0xffffffffu;  // padding lane of a triangle group

// The children's boxes in SoA (lo[axis][child]) and their words. Unused child slots repeat
// the last box and are masked off by n. W = 4: 128 bytes; W = 8: 256 bytes.
template <int W>
struct alignas(64) NodeW {
  float lo[3][W];
  float hi[3][W];
  std::uint32_t child[W];
  std::uint32_t n;  // children in use, 2..W
};
static_assert(sizeof(NodeW<4>) == 128 && sizeof(NodeW<8>) == 256);

// W triangles' vertices, SoA: v[3 * vertex + axis][lane], exact copies of the Triangle's.
// prim = index into SceneView.triangles, kNoPrim for padding lanes.
template <int W>
struct alignas(4 * W) TriW {
  float v[9][W];
  std::uint32_t prim[W];
};

// Per triangle group, the lanes whose hits are filtered (traverse.h's hit_counts): bit k of
// cull is lane k's RAIO_TRI_CULL_BACK, of alpha its RAIO_TRI_ALPHA_MASK. Kept beside the groups,
// not in them, so that scenes without such triangles keep the groups' size and hot loops.
struct GroupFilter {
  std::uint8_t cull = 0, alpha = 0;
};

template <int W>
struct AccelW {
  std::vector<NodeW<W>> nodes;  // nodes[0] is the root
  std::vector<TriW<W>> groups;
  std::vector<GroupFilter> filters;  // by group; empty when no triangle is filtered
};

// What a leaf needs to filter its hits as the shared traversal does: the groups' filter bits
// (null: no hit is filtered, the unfiltered frame) and the frame's flags (triangle_alpha's).
struct HitFilter {
  const GroupFilter* groups = nullptr;
  std::uint32_t flags = 0;
};

struct CpuAccelData {
  int width = 4;  // ray lanes: 4 (SSE2, a4 filled), 8 (AVX2, a8), 16 (AVX-512, a8)
  AccelW<4> a4;
  AccelW<8> a8;
};

// The AVX2 traversal (cpu_accel_avx2.cpp); call only where the CPU has AVX2.
void intersect_batch_avx2(const AccelW<8>& a, const gpu::SceneView& scene, const HitFilter& f,
                          const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n);
void occluded_batch_avx2(const AccelW<8>& a, const gpu::SceneView& scene, const HitFilter& f,
                         const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n, std::size_t stride);
// The AVX-512 traversal (cpu_accel_avx512.cpp): 16-ray packets; only where the CPU has AVX-512 F.
void intersect_batch_avx512(const AccelW<8>& a, const gpu::SceneView& scene, const HitFilter& f,
                            const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n);
void occluded_batch_avx512(const AccelW<8>& a, const gpu::SceneView& scene, const HitFilter& f,
                           const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n, std::size_t stride);

}  // namespace raio::cpu
