#version 460
#extension GL_GOOGLE_include_directive : require
// occlude: any-hit test of each ray's shadow items, lights in order, adding the radiance of
// the unblocked ones to the film. One invocation per ray keeps the additions into a pixel in
// the CPU's order. Counts the items it tested (tmax > 0) for the statistics.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "bindings.glsl"
#include "shared/stages.h"

void main() {
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  uint tested = 0u;
  if (i < queue_count(f)) {
    uint local = rays_in[i].pixel - f.tile_offset;
    for (uint l = 0u; l < SPEC_LIGHT_COUNT; ++l) {
      ShadowItem sh = shadows[i * SPEC_LIGHT_COUNT + l];
      if (sh.tmax > 0.0) {
        ++tested;
        if (!trace_any(f, sh.origin, sh.dir, sh.tmax)) film[local].rgb += sh.radiance;
      }
    }
  }
  // One atomic per subgroup rather than per invocation: lavapipe serializes atomics.
  uint sum = subgroupAdd(tested);
  if (subgroupElect() && sum > 0u) atomicAdd(counters[RAIO_COUNTER_SHADOW_TOTAL + pass.bounce], sum);
}
