#version 460
#extension GL_GOOGLE_include_directive : require
// occlude: any-hit test of each ray's shadow items, lights in order, adding the radiance of
// the unblocked ones to the film. One invocation per ray keeps the additions into a pixel in
// the CPU's order (the pixel is read once and written once; the sums round as the CPU's
// one-by-one additions do). Counts the items it tested (tmax > 0) for the statistics.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "bindings.glsl"
#include "shared/stages.h"
#include "lane_traverse.glsl"

void main() {
  load_uniforms();
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  uint tested = 0u;
  if (i < queue_count(f)) {
    uint local = ray_in_pixel(i);  // the film index
    vec4 px = film_in(local);
    bool lit = false;
    for (uint l = 0u; l < SPEC_LIGHT_COUNT; ++l) {
      ShadowItem sh = shadow_in(i * SPEC_LIGHT_COUNT + l);
      if (sh.tmax > 0.0) {
        ++tested;
        if (!trace_any_lanes(f, sh.origin, sh.dir, sh.tmax)) {
          px.rgb += sh.radiance;
          lit = true;
        }
      }
    }
    if (lit) film[local] = px;
  }
  // One atomic per subgroup rather than per invocation: lavapipe serializes atomics.
  uint sum = subgroupAdd(tested);
  if (subgroupElect() && sum > 0u) atomicAdd(counters[RAIO_COUNTER_SHADOW_TOTAL + u_pass.bounce], sum);
}
