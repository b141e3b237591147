// atan2 and acos for shading, the same bits on every device: +, *, / and sqrt only (each
// correctly rounded in IEEE single precision, never contracted), so no driver's atan() or
// acos() decides which texel an environment lookup reads (lavapipe's and the C library's
// differ in the last bits, which made a tile's sky depend on the device rendering it).
// Accuracy: a few 1e-7 radians, tested against std::atan2 / std::acos in tests/test_exact_pow.cpp.
#ifndef RAIO_EXACT_TRIG_H
#define RAIO_EXACT_TRIG_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// atan(a) for 0 <= a <= 1: reduced to |t| <= tan(pi/8) about pi/4, then the odd series.
RAIO_FN float exact_atan_unit(float a) {
  float base = 0.0f;
  float t = a;
  if (a > 0.414213562f) {
    base = 0.785398163f;  // pi/4; the coefficients are 1/17, 1/15, ... 1/3 as literals
    t = (a - 1.0f) / (a + 1.0f);
  }
  float t2 = t * t;
  float p = 0.0588235294f;
  p = 0.0666666667f - t2 * p;
  p = 0.0769230769f - t2 * p;
  p = 0.0909090909f - t2 * p;
  p = 0.111111111f - t2 * p;
  p = 0.142857143f - t2 * p;
  p = 0.2f - t2 * p;
  p = 0.333333333f - t2 * p;
  return base + (t - t * (t2 * p));
}

// atan2(y, x) in [-pi, pi]; 0 at the origin.
RAIO_FN float exact_atan2(float y, float x) {
  float ax = abs(x);
  float ay = abs(y);
  if (ax == 0.0f && ay == 0.0f) return 0.0f;
  float r = (ax >= ay) ? exact_atan_unit(ay / ax) : 1.57079633f - exact_atan_unit(ax / ay);
  if (x < 0.0f) r = 3.14159265f - r;
  return (y < 0.0f) ? -r : r;
}

// acos(x) for x in [-1, 1].
RAIO_FN float exact_acos(float x) { return exact_atan2(sqrt((1.0f - x) * (1.0f + x)), x); }

RAIO_NAMESPACE_END
#endif
