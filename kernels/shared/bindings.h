// The Vulkan kernels' interface, read by the host (engine/vulkan/) and by kernels/bindings.glsl:
// descriptor binding numbers, workgroup size, specialization constant ids and the layout of
// the device-side counter buffer. One definition, so host and kernels cannot disagree.
#ifndef RAIO_BINDINGS_H
#define RAIO_BINDINGS_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// Invocations per workgroup of every wavefront kernel (a multiple of every subgroup size
// seen: 8 on CPU-based devices, 32/64 on GPUs).
RAIO_CONST uint RAIO_WORKGROUP_SIZE = 64u;

// Set 0 bindings. Every binding is always written (absent buffers get a small dummy), so one
// descriptor set layout serves every kernel. Frame graph passes name a buffer by its storage
// binding (below 14); a buffer that a pass reads also appears at its texel twin (texel_twin),
// a uniform texel buffer view of RGBA32UI texels (the records of layout.h are multiples of 16
// bytes, floats travel as their bits). Which of the two a kernel reads is the device profile's
// choice (RAIO_SPEC_TEXEL_READS): a texel fetch is a branch-free gather where the compiler turns
// a storage-buffer load into a loop over SIMD lanes, a storage load is the fast path on a GPU.
RAIO_CONST uint RAIO_BIND_TRIANGLES = 0u;  // 3 words per Triangle
RAIO_CONST uint RAIO_BIND_NODES = 1u;      // 2 words per BvhNode
RAIO_CONST uint RAIO_BIND_NORMALS = 2u;    // storage only (36-byte records, read once per hit)
RAIO_CONST uint RAIO_BIND_MATERIALS = 3u;  // 4 words per Material
RAIO_CONST uint RAIO_BIND_LIGHTS = 4u;     // uniform: Light[RAIO_MAX_LIGHTS]
RAIO_CONST uint RAIO_BIND_CAMERA = 5u;     // uniform: FrameParams + Camera exceed 128 B of push
RAIO_CONST uint RAIO_BIND_FILM = 6u;       // 1 word per pixel
RAIO_CONST uint RAIO_BIND_AOV = 7u;
RAIO_CONST uint RAIO_BIND_RAYS_IN = 8u;   // the queue this bounce consumes (raygen fills it); 3 words per RayItem
RAIO_CONST uint RAIO_BIND_RAYS_OUT = 9u;  // the queue shade appends mirror rays to
RAIO_CONST uint RAIO_BIND_HITS = 10u;     // 1 word per HitItem
RAIO_CONST uint RAIO_BIND_SHADOWS = 11u;  // 3 words per ShadowItem
RAIO_CONST uint RAIO_BIND_COUNTERS = 12u;
RAIO_CONST uint RAIO_BIND_DISPATCH = 13u;  // VkDispatchIndirectCommand per bounce
// Texel twins (see above): the same buffers as RGBA32UI texel views.
RAIO_CONST uint RAIO_BIND_FILM_TEXELS = 14u;     // 1 per pixel
RAIO_CONST uint RAIO_BIND_RAYS_IN_TEXELS = 15u;  // 3 per RayItem
RAIO_CONST uint RAIO_BIND_HITS_TEXELS = 16u;     // 1 per HitItem
RAIO_CONST uint RAIO_BIND_SHADOWS_TEXELS = 17u;  // 3 per ShadowItem
RAIO_CONST uint RAIO_BIND_TRIANGLES_TEXELS = 18u;
RAIO_CONST uint RAIO_BIND_NODES_TEXELS = 19u;
RAIO_CONST uint RAIO_BIND_MATERIALS_TEXELS = 20u;
// Scene buffers of textured / vertex-coloured scenes (RAIO_FLAG_SHADING_INPUTS; dummies else),
// read through texel views on every device profile (no storage twin: they are read per hit,
// not per traversal step). Graph passes name them by these bindings. Every texture of the
// scene lives in one pool of 32-bit words addressed by TextureRef.offset, so no descriptor
// array (and no descriptor indexing, which lavapipe lacks) is needed.
RAIO_CONST uint RAIO_BIND_TEXEL_POOL = 21u;         // R32_UINT texels: the sRGB table, then images
RAIO_CONST uint RAIO_BIND_SHADING_MATERIALS = 22u;  // texels: 5 per ShadingMaterial
RAIO_CONST uint RAIO_BIND_TEXTURE_REFS = 23u;       // texels: 3 per TextureRef
RAIO_CONST uint RAIO_BIND_UVS = 24u;                // texels: 3 per TriangleUVs
RAIO_CONST uint RAIO_BIND_COLORS = 25u;             // texels: 3 per TriangleColors
RAIO_CONST uint RAIO_BIND_TANGENTS = 26u;           // texels: 3 per TriangleTangents
RAIO_CONST uint RAIO_BINDING_COUNT = 27u;
RAIO_CONST uint RAIO_NO_TWIN = 0xffffffffu;

// Descriptor kind of each binding, for the host's layout and writes.
RAIO_CONST uint RAIO_KIND_STORAGE = 0u;
RAIO_CONST uint RAIO_KIND_UNIFORM = 1u;
RAIO_CONST uint RAIO_KIND_TEXELS = 2u;  // uniform texel buffer, VK_FORMAT_R32G32B32A32_UINT
RAIO_CONST uint RAIO_KIND_WORDS = 3u;   // uniform texel buffer, VK_FORMAT_R32_UINT

RAIO_FN uint binding_kind(uint b) {
  if (b == RAIO_BIND_TEXEL_POOL) return RAIO_KIND_WORDS;
  if (b >= RAIO_BIND_FILM_TEXELS) return RAIO_KIND_TEXELS;
  if (b == RAIO_BIND_LIGHTS || b == RAIO_BIND_CAMERA) return RAIO_KIND_UNIFORM;
  return RAIO_KIND_STORAGE;
}

// The texel view binding of a storage binding's buffer, or RAIO_NO_TWIN.
RAIO_FN uint texel_twin(uint b) {
  if (b == RAIO_BIND_FILM) return RAIO_BIND_FILM_TEXELS;
  if (b == RAIO_BIND_RAYS_IN) return RAIO_BIND_RAYS_IN_TEXELS;
  if (b == RAIO_BIND_HITS) return RAIO_BIND_HITS_TEXELS;
  if (b == RAIO_BIND_SHADOWS) return RAIO_BIND_SHADOWS_TEXELS;
  if (b == RAIO_BIND_TRIANGLES) return RAIO_BIND_TRIANGLES_TEXELS;
  if (b == RAIO_BIND_NODES) return RAIO_BIND_NODES_TEXELS;
  if (b == RAIO_BIND_MATERIALS) return RAIO_BIND_MATERIALS_TEXELS;
  return RAIO_NO_TWIN;
}

// Specialization constants: the frame's flags and light count become compile-time constants,
// so the compiler drops BVH, normal, AOV and shadow code a scene does not use; the device
// profile's choices (engine/vulkan/device_profile.h) likewise.
RAIO_CONST uint RAIO_SPEC_FLAGS = 0u;
RAIO_CONST uint RAIO_SPEC_LIGHT_COUNT = 1u;
RAIO_CONST uint RAIO_SPEC_HAS_OUTPUT_QUEUE = 2u;  // shade appends mirror rays (the pass writes RAYS_OUT)
RAIO_CONST uint RAIO_SPEC_TEXEL_READS = 3u;       // reads through the texel twins, else storage
// Contiguous ranges of workgroups the device splits one dispatch into, in order (1 on a
// device that schedules workgroups dynamically): raygen deals a tile's row pairs over them.
RAIO_CONST uint RAIO_SPEC_DISPATCH_RANGES = 4u;

// The depth limit, owned here for every layer: `--depth` accepts 0..RAIO_MAX_DEPTH mirror
// bounces, and the counter buffer tracks bounces 0..RAIO_MAX_DEPTH.
RAIO_CONST uint RAIO_MAX_DEPTH = 64u;

// Counter buffer: queue counts per bounce (set by queue_args) and the tile's totals for the
// statistics (zeroed per tile, read back once after each submit).
RAIO_CONST uint RAIO_MAX_TRACKED_BOUNCES = RAIO_MAX_DEPTH + 1u;
RAIO_CONST uint RAIO_COUNTER_QUEUE = 0u;                                     // live count, bounce b
RAIO_CONST uint RAIO_COUNTER_RAY_TOTAL = RAIO_MAX_TRACKED_BOUNCES;           // rays over samples
RAIO_CONST uint RAIO_COUNTER_SHADOW_TOTAL = 2u * RAIO_MAX_TRACKED_BOUNCES;   // shadow rays tested
RAIO_CONST uint RAIO_COUNTER_WORDS = 3u * RAIO_MAX_TRACKED_BOUNCES;

// Per-dispatch push constants besides FrameParams.
struct PassParams {
  uint bounce;
  uint writes_aov;       // the pass adds to the graph's AOV buffer (shade, with AOVs asked)
  uint range_row_pairs;  // (tile rows / 2) / RAIO_SPEC_DISPATCH_RANGES: raygen's deal of rows
  uint pad;
};

RAIO_NAMESPACE_END

#ifdef __cplusplus
namespace raio::gpu {
static_assert(sizeof(PassParams) == 16);
}
#endif

#endif
