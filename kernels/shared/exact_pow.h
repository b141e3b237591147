// pow(x, y) for shading, the same bits on every device: written with +, *, / and bit moves
// only (each correctly rounded in IEEE single precision and never contracted: -ffp-contract=off
// on the CPU, NoContraction in the kernels), so no driver's pow(), exp2() or log2() decides a
// pixel. Built-in pow() is exp2(y * log2(x)) of driver precision (a software driver's was seen
// to differ from the C library's in the last bit), which made a tile's pixels depend on the
// device rendering it.
// Accuracy: a few ulps of x^y (log2 by the atanh series on [sqrt(1/2), sqrt(2)), exp2 by its
// Taylor series on [-1/2, 1/2]), tested against std::pow in tests/test_shading.cpp.
#ifndef RAIO_EXACT_POW_H
#define RAIO_EXACT_POW_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// x > 0 and finite (subnormals are read as their exponent's lower bound: x^y is 0 there).
RAIO_FN float exact_log2(float x) {
  int bits = floatBitsToInt(x);
  int e = ((bits >> 23) & 255) - 127;
  float m = intBitsToFloat((bits & 8388607) | 1065353216);  // mantissa in [1, 2)
  if (m > 1.41421356f) {
    m = m * 0.5f;
    e = e + 1;
  }
  float t = (m - 1.0f) / (m + 1.0f);  // |t| < 0.172: log(m) = 2 atanh(t)
  float t2 = t * t;
  float p = t2 * (0.333333333f + t2 * (0.2f + t2 * (0.142857143f + t2 * 0.111111111f)));
  return float(e) + 2.88539008f * (t + t * p);  // 2 / ln 2
}

// 2^v, 0 below 2^-126.
RAIO_FN float exact_exp2(float v) {
  if (v < -126.0f) return 0.0f;
  v = min(v, 127.0f);
  float n = floor(v + 0.5f);
  float x = (v - n) * 0.693147181f;  // |x| <= ln 2 / 2
  float p = 1.0f + x * (1.0f + x * (0.5f + x * (0.166666667f + x * (0.0416666667f + x * (0.00833333333f +
                   x * (0.00138888889f + x * 0.000198412698f))))));
  return p * intBitsToFloat((int(n) + 127) << 23);
}

// x^y for x > 0 (shading: x a cosine in (0, 1], y a shininess in [1, 10000]).
RAIO_FN float exact_pow(float x, float y) { return exact_exp2(y * exact_log2(x)); }

RAIO_NAMESPACE_END
#endif
