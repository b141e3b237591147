// The Vulkan kernels' interface, read by the host (engine/vulkan/) and by kernels/bindings.glsl:
// descriptor binding numbers, workgroup size, specialization constant ids and the layout of
// the device-side counter buffer. One definition, so host and kernels cannot disagree.
#ifndef RAIO_BINDINGS_H
#define RAIO_BINDINGS_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// Invocations per workgroup of every wavefront kernel (a multiple of every subgroup size
// seen: 8 on lavapipe, 32/64 on GPUs).
RAIO_CONST uint RAIO_WORKGROUP_SIZE = 64u;

// Set 0 bindings. Every binding is always written (absent buffers get a small dummy), so one
// descriptor set layout serves every kernel.
//
// How a binding is read decides lavapipe's speed more than anything else: it turns a storage
// buffer access into a loop over the 8 lanes with a branch per lane and per component (bounds
// and execution mask), while a texel fetch or a uniform-buffer load is a branch-free gather.
// So everything a kernel only reads is a uniform texel buffer of RGBA32UI texels (16 bytes;
// the records of layout.h are multiples of 16 bytes, floats travel as their bits), or a uniform
// buffer when its size is bounded; storage buffers are left for writes and atomics. A wavefront
// buffer that one pass writes and a later one reads has both: a storage binding and a texel
// view of the same VkBuffer.
RAIO_CONST uint RAIO_BIND_TRIANGLES = 0u;  // texels: 3 per Triangle
RAIO_CONST uint RAIO_BIND_NODES = 1u;      // texels: 2 per BvhNode
RAIO_CONST uint RAIO_BIND_NORMALS = 2u;    // storage (36-byte records, read once per hit)
RAIO_CONST uint RAIO_BIND_MATERIALS = 3u;  // texels: 4 per Material
RAIO_CONST uint RAIO_BIND_LIGHTS = 4u;     // uniform: Light[RAIO_MAX_LIGHTS]
RAIO_CONST uint RAIO_BIND_CAMERA = 5u;  // uniform: FrameParams + Camera exceed 128 B of push
RAIO_CONST uint RAIO_BIND_FILM = 6u;
RAIO_CONST uint RAIO_BIND_AOV = 7u;
RAIO_CONST uint RAIO_BIND_RAYS_IN = 8u;   // the queue this bounce consumes (raygen fills it)
RAIO_CONST uint RAIO_BIND_RAYS_OUT = 9u;  // the queue shade appends mirror rays to
RAIO_CONST uint RAIO_BIND_HITS = 10u;
RAIO_CONST uint RAIO_BIND_SHADOWS = 11u;
RAIO_CONST uint RAIO_BIND_COUNTERS = 12u;
RAIO_CONST uint RAIO_BIND_DISPATCH = 13u;  // VkDispatchIndirectCommand per bounce
// Texel views of the wavefront buffers above, for the passes that read them.
RAIO_CONST uint RAIO_BIND_FILM_TEXELS = 14u;     // 1 per pixel
RAIO_CONST uint RAIO_BIND_RAYS_IN_TEXELS = 15u;  // 3 per RayItem
RAIO_CONST uint RAIO_BIND_HITS_TEXELS = 16u;     // 1 per HitItem
RAIO_CONST uint RAIO_BIND_SHADOWS_TEXELS = 17u;  // 3 per ShadowItem
// Scene buffers of textured / vertex-coloured scenes (RAIO_FLAG_SHADING_INPUTS; dummies else).
// Every texture of the scene lives in one pool of 32-bit words addressed by TextureRef.offset,
// so no descriptor array (and no descriptor indexing, which lavapipe lacks) is needed.
RAIO_CONST uint RAIO_BIND_TEXEL_POOL = 18u;         // R32_UINT texels: the sRGB table, then images
RAIO_CONST uint RAIO_BIND_SHADING_MATERIALS = 19u;  // texels: 5 per ShadingMaterial
RAIO_CONST uint RAIO_BIND_TEXTURE_REFS = 20u;       // texels: 3 per TextureRef
RAIO_CONST uint RAIO_BIND_UVS = 21u;                // texels: 3 per TriangleUVs
RAIO_CONST uint RAIO_BIND_COLORS = 22u;             // texels: 3 per TriangleColors
RAIO_CONST uint RAIO_BIND_TANGENTS = 23u;           // texels: 3 per TriangleTangents
RAIO_CONST uint RAIO_BINDING_COUNT = 24u;

// Descriptor kind of each binding, for the host's layout and writes.
RAIO_CONST uint RAIO_KIND_STORAGE = 0u;
RAIO_CONST uint RAIO_KIND_UNIFORM = 1u;
RAIO_CONST uint RAIO_KIND_TEXELS = 2u;  // uniform texel buffer, VK_FORMAT_R32G32B32A32_UINT
RAIO_CONST uint RAIO_KIND_WORDS = 3u;   // uniform texel buffer, VK_FORMAT_R32_UINT

RAIO_FN uint binding_kind(uint b) {
  if (b == RAIO_BIND_TEXEL_POOL) return RAIO_KIND_WORDS;
  if (b == RAIO_BIND_TRIANGLES || b == RAIO_BIND_NODES || b == RAIO_BIND_MATERIALS || b >= RAIO_BIND_FILM_TEXELS)
    return RAIO_KIND_TEXELS;
  if (b == RAIO_BIND_LIGHTS || b == RAIO_BIND_CAMERA) return RAIO_KIND_UNIFORM;
  return RAIO_KIND_STORAGE;
}

// Specialization constants: the frame's flags and light count become compile-time constants,
// so the JIT drops BVH, normal, AOV and shadow code a scene does not use.
RAIO_CONST uint RAIO_SPEC_FLAGS = 0u;
RAIO_CONST uint RAIO_SPEC_LIGHT_COUNT = 1u;
RAIO_CONST uint RAIO_SPEC_HAS_OUTPUT_QUEUE = 2u;  // shade appends mirror rays (graph has one)

// Counter buffer: queue counts per bounce (reset per sample by queue_args) and per-tile
// totals for the statistics, read back once after the tile's submit.
RAIO_CONST uint RAIO_MAX_TRACKED_BOUNCES = 32u;
RAIO_CONST uint RAIO_COUNTER_QUEUE = 0u;                                // live count, bounce b
RAIO_CONST uint RAIO_COUNTER_RAY_TOTAL = RAIO_MAX_TRACKED_BOUNCES;      // rays over samples
RAIO_CONST uint RAIO_COUNTER_SHADOW_TOTAL = 2u * RAIO_MAX_TRACKED_BOUNCES;  // shadow rays tested
RAIO_CONST uint RAIO_COUNTER_WORDS = 3u * RAIO_MAX_TRACKED_BOUNCES;

// Per-dispatch push constants besides FrameParams.
struct PassParams {
  uint bounce;
  uint writes_aov;  // the pass writes the graph's AOV buffer (shade of bounce 0)
  // Contiguous ranges of workgroups the device splits one dispatch into (lavapipe: one per
  // thread, lp_cs_tpool.c), for raygen to deal rows over; 1 on a GPU.
  uint dispatch_ranges;
  uint range_row_pairs;  // (tile_pixels / (2 * width)) / dispatch_ranges: raygen's deal of rows
};

RAIO_NAMESPACE_END

#ifdef __cplusplus
namespace raio::gpu {
static_assert(sizeof(PassParams) == 16);
}
#endif

#endif
