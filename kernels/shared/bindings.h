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
RAIO_CONST uint RAIO_BIND_TRIANGLES = 0u;
RAIO_CONST uint RAIO_BIND_NODES = 1u;
RAIO_CONST uint RAIO_BIND_NORMALS = 2u;
RAIO_CONST uint RAIO_BIND_MATERIALS = 3u;
RAIO_CONST uint RAIO_BIND_LIGHTS = 4u;
RAIO_CONST uint RAIO_BIND_CAMERA = 5u;  // uniform: FrameParams + Camera exceed 128 B of push
RAIO_CONST uint RAIO_BIND_FILM = 6u;
RAIO_CONST uint RAIO_BIND_AOV = 7u;
RAIO_CONST uint RAIO_BIND_RAYS_IN = 8u;   // the queue this bounce consumes
RAIO_CONST uint RAIO_BIND_RAYS_OUT = 9u;  // the queue shade appends mirror rays to
RAIO_CONST uint RAIO_BIND_HITS = 10u;
RAIO_CONST uint RAIO_BIND_SHADOWS = 11u;
RAIO_CONST uint RAIO_BIND_COUNTERS = 12u;
RAIO_CONST uint RAIO_BIND_DISPATCH = 13u;  // VkDispatchIndirectCommand per bounce
RAIO_CONST uint RAIO_BINDING_COUNT = 14u;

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
  uint pad1;
  uint pad2;
};

RAIO_NAMESPACE_END

#ifdef __cplusplus
namespace raio::gpu {
static_assert(sizeof(PassParams) == 16);
}
#endif

#endif
