// Secondary ray origins, after Wachter & Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection" (Ray Tracing Gems, 2019): move the hit point along the geometric normal
// by a number of ulps that grows with its magnitude, so no epsilon depends on scene scale.
#ifndef RAIO_RAY_OFFSET_H
#define RAIO_RAY_OFFSET_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

RAIO_CONST float RAIO_OFFSET_ORIGIN = 1.0f / 32.0f;
RAIO_CONST float RAIO_OFFSET_FLOAT_SCALE = 1.0f / 65536.0f;
RAIO_CONST float RAIO_OFFSET_INT_SCALE = 256.0f;

RAIO_FN float offset_component(float p, float n) {
  int of_i = int(RAIO_OFFSET_INT_SCALE * n);
  float p_i = intBitsToFloat(floatBitsToInt(p) + ((p < 0.0f) ? -of_i : of_i));
  return abs(p) < RAIO_OFFSET_ORIGIN ? p + RAIO_OFFSET_FLOAT_SCALE * n : p_i;
}

// n: unit geometric normal on the side the new ray leaves from.
RAIO_FN vec3 offset_ray_origin(vec3 p, vec3 n) {
  return vec3(offset_component(p.x, n.x), offset_component(p.y, n.y), offset_component(p.z, n.z));
}

RAIO_NAMESPACE_END
#endif
