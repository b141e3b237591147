// Ray/box slab test with the conservative padding of Ize, "Robust BVH Ray Traversal" (JCGT
// 2013): the far distance is enlarged by 2 gamma(3) so rounding never culls a box that the ray
// touches, and traversal never loses a hit at a box edge.
#ifndef RAIO_BOX_INTERSECT_H
#define RAIO_BOX_INTERSECT_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// 1 + 2 * gamma(3), gamma(n) = n u / (1 - n u), u = 2^-24.
RAIO_CONST float RAIO_SLAB_PAD = 1.0000003576278687f;

// inv_dir = 1 / dir per component (infinities for zero components are fine: IEEE gives
// the right slab for them). Returns the entry distance, or a negative value on a miss.
RAIO_FN float intersect_box(vec3 org, vec3 inv_dir, vec3 bmin, vec3 bmax, float tmax) {
  vec3 t0 = (bmin - org) * inv_dir;
  vec3 t1 = (bmax - org) * inv_dir;
  vec3 tn = min(t0, t1);
  vec3 tf = max(t0, t1);
  float tnear = max(max(tn.x, tn.y), max(tn.z, 0.0f));
  float tfar = min(min(tf.x, tf.y), min(tf.z, tmax)) * RAIO_SLAB_PAD;
  return (tnear <= tfar) ? tnear : -1.0f;
}

RAIO_NAMESPACE_END
#endif
