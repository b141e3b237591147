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

// intersect_box's answer (the same hit or miss, the same entry distance up to the sign of a
// zero) from fewer instructions where GLSL's float min and max are costly (a compiler that
// gives them NaN semantics spends three instructions on each). neg = lessThan(inv_dir, vec3(0)), per ray.
// - The planes a ray enters and leaves are picked by the signs of its inverse direction, so
//   per axis the entry and exit distances need no min/max: with bmin <= bmax and a finite,
//   non-zero inverse (safe_inverse), (bmin - o) * inv <= (bmax - o) * inv for inv > 0 and the
//   reverse for inv < 0 (rounding is monotonic), which is what min(t0, t1) picks.
// - max(tn, 0) and min(tf, tmax) are taken on the float bits as signed integers: that order is
//   the float order for non-negative values, and a negative value either loses to 0 (entry)
//   or makes the exit negative: a miss either way.
// - + 0.0 turns an exit distance of -0.0 (the origin on a far plane, as a shadow ray from a
//   surface often is) into +0.0: -0.0's bits are the smallest integer, which would otherwise
//   hide a negative exit on another axis and turn a miss into a hit.
// No NaN can occur: the inputs are finite and inv has no zeros or infinities.
RAIO_FN float intersect_box_signs(vec3 org, vec3 inv_dir, bvec3 neg, vec3 bmin, vec3 bmax, float tmax) {
  vec3 tn = (mix(bmin, bmax, neg) - org) * inv_dir;
  RAIO_PRECISE vec3 tf = (mix(bmax, bmin, neg) - org) * inv_dir + vec3(0.0f);
  int n = max(max(floatBitsToInt(tn.x), floatBitsToInt(tn.y)), max(floatBitsToInt(tn.z), 0));
  int f = min(min(floatBitsToInt(tf.x), floatBitsToInt(tf.y)), min(floatBitsToInt(tf.z), floatBitsToInt(tmax)));
  float tnear = intBitsToFloat(n);
  return (tnear <= intBitsToFloat(f) * RAIO_SLAB_PAD) ? tnear : -1.0f;
}

RAIO_NAMESPACE_END
#endif
