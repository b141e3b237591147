// Integer quotient and remainder for the kernels through a float division. On SIMD shader
// compilers without a vector integer divide a uint division is scalarized, one
// hardware divide per lane; the float one is a single vector instruction. Exact, not
// approximate: float(a) / float(b) is within 3 * 2^-24 relative (a 2.5 ulp division still
// leaves it within one) of a / b, so for quotients below 2^21 the truncated value is off by at
// most one and the integer fix-up makes it floor(a / b). Callers divide pixel and sample
// indices by image widths and sample-grid sides, far inside that range (and a + b < 2^32).
#ifndef RAIO_EXACT_DIV_H
#define RAIO_EXACT_DIV_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// (a / b, a % b) for b > 0 by the float division.
RAIO_FN uvec2 divmod_by_float(uint a, uint b) {
  uint q = uint(float(a) / float(b));
  q = (q * b > a) ? q - 1u : (((q + 1u) * b <= a) ? q + 1u : q);
  return uvec2(q, a - q * b);
}

// (a / b, a % b) for b > 0: the same values on both backends, each computed the way its
// target does fastest (a scalar CPU divides faster than it converts, divides and fixes up).
RAIO_FN uvec2 exact_divmod(uint a, uint b) {
#ifdef __cplusplus
  return uvec2(a / b, a % b);
#else
  return divmod_by_float(a, b);
#endif
}

RAIO_NAMESPACE_END
#endif
