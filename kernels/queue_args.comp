#version 460
#extension GL_GOOGLE_include_directive : require
// Bookkeeping before bounce b's passes, one invocation: the live count of b's queue becomes
// the VkDispatchIndirectCommand its passes launch with, is added to the tile's ray total, and
// the next bounce's queue is emptied for shade to append to. The host never reads a count
// between stages.
#define RAIO_LOCAL_SIZE_SET
#include "bindings.glsl"

layout(local_size_x = 1) in;

void main() {
  uint b = pass.bounce;
  uint n = b == 0u ? push_fp.tile_pixels : counters[RAIO_COUNTER_QUEUE + b];
  counters[RAIO_COUNTER_QUEUE + b] = n;
  dispatch_args[b] = uvec3((n + RAIO_WORKGROUP_SIZE - 1u) / RAIO_WORKGROUP_SIZE, 1u, 1u);
  counters[RAIO_COUNTER_RAY_TOTAL + b] += n;
  if (b + 1u < RAIO_MAX_TRACKED_BOUNCES) counters[RAIO_COUNTER_QUEUE + b + 1u] = 0u;
}
