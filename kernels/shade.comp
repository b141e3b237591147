#version 460
#extension GL_GOOGLE_include_directive : require
// shade: ambient term into the film, one shadow item per light slot, the mirror ray appended
// to the next bounce's queue (device atomic), and the AOV terms of every sample. The
// same per-item order of film additions as cpu/: this pass adds before occlude does.
#include "bindings.glsl"
#include "shared/stages.h"

void main() {
  load_uniforms();
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  if (i >= queue_count(f)) return;
  RayItem r = ray_in_bounce(i, u_pass.bounce);
  HitItem h = hit_in(i);
  uint local = r.pixel;  // the film index
  bool want_aov = (f.flags & RAIO_FLAG_WRITE_AOV) != 0u && u_pass.writes_aov != 0u && aov_pending(r);
  if (h.prim == RAIO_NO_HIT) {
    if (want_aov) {
      AovItem a = load_aov(local);
      aov_add_escape(a, f, u_camera, r);
      store_aov(local, a);
    }
    if ((f.flags & RAIO_FLAG_SKY) != 0u) {
      vec4 px = film_in(local);
      film[local] = vec4(px.rgb + shade_miss(u_camera, r), px.w);
    }
    ShadowItem sh;
    sh.origin = vec3(0.0);
    sh.tmax = 0.0;
    sh.dir = vec3(0.0, 0.0, 1.0);
    sh.pixel = r.pixel;
    sh.radiance = vec3(0.0);
    sh.pad = 0u;
    for (uint l = 0u; l < SPEC_LIGHT_COUNT; ++l) store_shadow(i * SPEC_LIGHT_COUNT + l, sh);
    return;
  }
  SurfacePoint s = shading_point(f, u_camera, r, h);
  vec4 px = film_in(local);
  film[local] = vec4(px.rgb + shade_ambient(f, r, s), px.w + film_coverage(r));
  for (uint l = 0u; l < SPEC_LIGHT_COUNT; ++l) store_shadow(i * SPEC_LIGHT_COUNT + l, shadow_item(r, s, l));
  RayItem next;
  bool reflected = false;
  if (SPEC_HAS_OUTPUT_QUEUE) reflected = reflection_item(f, r, s, next);
  if (want_aov) {
    AovItem a = load_aov(local);
    if (aov_add_hit(a, f, u_camera, r, h, s, reflected)) next.depth |= RAIO_DEPTH_AOV_PENDING;
    store_aov(local, a);
  }
  if (reflected) {
    uint slot = atomicAdd(counters[RAIO_COUNTER_QUEUE + u_pass.bounce + 1u], 1u);
    store_ray_out(slot, next);
  }
}
