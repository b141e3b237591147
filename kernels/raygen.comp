#version 460
#extension GL_GOOGLE_include_directive : require
// raygen: one camera ray per tile pixel into the bounce-0 queue (rays_in of bounce 0).
#include "bindings.glsl"
#include "shared/stages.h"

void main() {
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  if (i >= f.tile_pixels) return;
  store_ray_in(i, raygen_item(f, camera, i));
}
