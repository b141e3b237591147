#version 460
#extension GL_GOOGLE_include_directive : require
// The paper's F7 test: each camera ray's direction as a colour, no intersection.
#include "bindings.glsl"
#include "shared/stages.h"

void main() {
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  if (i >= queue_count(f)) return;
  RayItem r = rays_in[i];
  film[r.pixel - f.tile_offset].rgb += direction_color(r);
}
