#version 460
#extension GL_GOOGLE_include_directive : require
// The paper's F6 test: a colour from each pixel's y, no rays.
#include "bindings.glsl"
#include "shared/stages.h"

void main() {
  load_uniforms();
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  if (i >= f.tile_pixels) return;
  vec4 px = film_in(i);
  film[i] = vec4(px.rgb + fill_color(f, i, false), px.w);
}
