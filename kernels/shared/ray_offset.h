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

// offset_component and offset_ray_origin, written over lane types, are in shading.h.

RAIO_NAMESPACE_END
#endif
