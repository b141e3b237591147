#version 460
#extension GL_GOOGLE_include_directive : require
// The paper's F7 test: each camera ray's direction as a colour, no intersection.
#include "bindings.glsl"
#include "shared/stages.h"

void main() {
  load_uniforms();
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  if (i >= queue_count(f)) return;
  RayItem r = ray_in_bounce(i, u_pass.bounce);
  uint local = r.pixel;  // the film index
  vec4 px = film_in(local);
  film[local] = vec4(px.rgb + direction_color(r), px.w);
}
