#version 460
#extension GL_GOOGLE_include_directive : require
// intersect: closest hit of every live ray of this bounce's queue.
#include "bindings.glsl"
#include "shared/stages.h"
#include "lane_traverse.glsl"

void main() {
  load_uniforms();
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  if (i >= queue_count(f)) return;
  RayItem r = ray_in(i);
  store_hit(i, trace_closest_lanes(f, r.origin, r.dir, r.tmax));
}
