#version 460
#extension GL_GOOGLE_include_directive : require
// The paper's F5 test: a colour from each pixel's x, no rays.
#include "bindings.glsl"
#include "shared/stages.h"

void main() {
  load_uniforms();
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  if (i >= f.tile_pixels) return;
  uvec3 p = tile_pixel(f, i);
  vec4 px = film_in(p.z);
  film[p.z] = vec4(px.rgb + fill_color(f, p.x, p.y, true), px.w);
}
