// The CPU-only acceleration layout (private to cpu/cpu_accel*.cpp): 4-wide nodes collapsed from
// the binary BVH and leaf triangles copied into SoA groups of four for the SIMD watertight test.
#pragma once
#include <cstdint>
#include <vector>

#include "cpu_intersect.h"

namespace raio::cpu {

// A child word: interior child = Node4 index; leaf = kLeafBit | groups << kGroupShift | first.
inline constexpr std::uint32_t kLeafBit = 0x80000000u;
inline constexpr std::uint32_t kGroupShift = 27;
inline constexpr std::uint32_t kFirstMask = (1u << kGroupShift) - 1u;
inline constexpr std::uint32_t kNoPrim = 0xffffffffu;  // padding lane of a Tri4

// 128 bytes, two cache lines: the children's boxes in SoA (lo[axis][child]) and their words.
// Unused child slots repeat the last box and are masked off by n.
struct alignas(64) Node4 {
  float lo[3][4];
  float hi[3][4];
  std::uint32_t child[4];
  std::uint32_t n;  // children in use, 2..4
  std::uint32_t pad[3];
};
static_assert(sizeof(Node4) == 128);

// Four triangles' vertices, SoA: v[3 * vertex + axis][lane], exact copies of the Triangle's.
// prim = index into SceneView.triangles, kNoPrim for padding lanes.
struct alignas(16) Tri4 {
  float v[9][4];
  std::uint32_t prim[4];
};
static_assert(sizeof(Tri4) == 160);

struct CpuAccelData {
  std::vector<Node4> nodes;  // nodes[0] is the root; empty when the whole tree is one leaf
  std::vector<Tri4> groups;
};

}  // namespace raio::cpu
