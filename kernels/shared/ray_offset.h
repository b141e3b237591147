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
  // A normal that is not finite (inf/NaN out of absurd vertex data) moves nothing: converting
  // it to int would be undefined on the host.
  int of_i = abs(n) <= 2.0f ? int(RAIO_OFFSET_INT_SCALE * n) : 0;
  // The ulp step is added to the bits as unsigned: a negative denormal's bits (0x800000xx) plus
  // a negative step overflow a signed int (undefined on the host, found by fuzzing); that sum
  // is discarded below for |p| < RAIO_OFFSET_ORIGIN, but it is still computed. Unsigned wraps
  // in C++ and GLSL alike, to the same bits.
  uint step = uint((p < 0.0f) ? -of_i : of_i);
  float p_i = uintBitsToFloat(floatBitsToUint(p) + step);
  return abs(p) < RAIO_OFFSET_ORIGIN ? p + RAIO_OFFSET_FLOAT_SCALE * n : p_i;
}

// n: unit geometric normal on the side the new ray leaves from.
RAIO_FN vec3 offset_ray_origin(vec3 p, vec3 n) {
  return vec3(offset_component(p.x, n.x), offset_component(p.y, n.y), offset_component(p.z, n.z));
}

RAIO_NAMESPACE_END
#endif
