// Binned-SAH BVH builder (parallel, oneTBB) producing the flattened binary nodes that both
// traversals read (kernels/shared/traverse.h: interior count == 0 with children at
// child_or_first and child_or_first + 1; leaf = triangles [child_or_first, +count)).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "prepared_scene.h"
#include "shared/layout.h"

namespace raio {

// Depth (edges from the root to the deepest leaf) the builder never exceeds. Closest-hit keeps
// at most one node per level on its stack and any-hit one more, so this must stay below
// RAIO_BVH_STACK (64) in traverse.h; test_bvh checks both.
inline constexpr std::uint32_t kBvhMaxDepth = 60;
inline constexpr std::uint32_t kBvhMaxLeaf = 8;  // SAH may stop earlier, never later

struct BvhBuildResult {
  std::vector<gpu::BvhNode> nodes;  // nodes[0] is the root; empty for zero triangles
  // order[i] = index (in the input span) of the triangle the leaves reference at position i.
  std::vector<std::uint32_t> order;
  BvhStats stats;
};

// Triangles must have finite vertices (the scene loader drops the others); zero-area,
// coincident and axis-flat ones are fine.
BvhBuildResult build_bvh(std::span<const gpu::Triangle> triangles);

}  // namespace raio
