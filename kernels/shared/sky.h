// What a ray that leaves the scene sees (RAIO_FLAG_SKY): the background colour, or an
// equirectangular environment (SkyParams) sampled with the same code as every texture; its
// level of detail is the ray cone's spread angle against the angle of one texel row.
#ifndef RAIO_SKY_H
#define RAIO_SKY_H
#include "exact_trig.h"
#include "layout.h"
#include "phong.h"
#include "scene_access.h"
#include "texture_sample.h"

RAIO_NAMESPACE_BEGIN

// Texture coordinates of direction d (unit) in the environment: u grows with the azimuth
// from -Z towards +X, v from +Y (0) to -Y (1).
RAIO_FN vec2 environment_uv(vec3 d) {
  float u = 0.5f + exact_atan2(d.x, -d.z) * (0.5f / RAIO_PI);
  float v = exact_acos(clamp(d.y, -1.0f, 1.0f)) * (1.0f / RAIO_PI);
  return vec2(u, v);
}

RAIO_FN vec3 sky_radiance(RAIO_SCENE_PARAMS RAIO_IN(Camera) cam, vec3 dir) {
  SkyParams sk = RAIO_SKY;
  if (sk.environment == RAIO_NO_TEXTURE) return sk.background;
  // The environment turned by the rotation: look the direction up turned back.
  vec3 d = vec3(sk.rotation_cos * dir.x - sk.rotation_sin * dir.z, dir.y,
                sk.rotation_sin * dir.x + sk.rotation_cos * dir.z);
  vec2 uv = environment_uv(d);
  vec4 c = sample_texture(RAIO_SCENE_ARGS sk.environment, vec4(uv.x, uv.y, uv.x, uv.y), vec2(lod_log2(cam.cone_spread)));
  return vec3(c.x, c.y, c.z) * sk.scale;
}

RAIO_NAMESPACE_END
#endif
