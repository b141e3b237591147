// Counter-based random numbers: a sample's value depends only on (pixel, sample, seed, draw),
// never on which thread or invocation computes it, so images are identical for any thread
// count and on both backends.
#ifndef RAIO_RNG_H
#define RAIO_RNG_H
#include "exact_div.h"
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// PCG-RXS-M-XS 32-bit hash (Jarzynski & Olano 2020, "Hash functions for GPU rendering").
RAIO_FN uint pcg_hash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

RAIO_FN uint rng_seed(uint pixel, uint sample_index, uint seed) {
  return pcg_hash(pixel ^ pcg_hash(sample_index ^ pcg_hash(seed)));
}

// Uniform float in [0, 1): the top 24 bits, so the value is exactly representable.
RAIO_FN float rng_next(RAIO_INOUT(uint) state) {
  state = pcg_hash(state);
  return float(state >> 8u) * (1.0f / 16777216.0f);
}

// Sub-pixel position of a sample: the centre at 1 spp; above that a jittered point in stratum
// (s mod nx, s / nx) of an nx-by-ny grid, nx = ceil(sqrt(spp)).
RAIO_FN vec2 sample_offset(uint sample_index, uint spp, RAIO_INOUT(uint) state) {
  if (spp <= 1u) return vec2(0.5f, 0.5f);
  uint nx = uint(ceil(sqrt(float(spp))));
  uint ny = exact_divmod(spp + nx - 1u, nx).x;
  uvec2 sxy = exact_divmod(sample_index, nx);
  uint sx = sxy.y;
  uint sy = sxy.x;
  float jx = rng_next(state);
  float jy = rng_next(state);
  return vec2((float(sx) + jx) / float(nx), (float(sy) + jy) / float(ny));
}

// Sub-pixel position of sample `sample_index` when the render may stop after any number of
// samples: the R2 sequence (Roberts 2018, the plastic number's additive recurrence), whose
// every prefix is evenly spread, rotated per pixel (Cranley-Patterson) so that each sample is
// uniform over the pixel and any prefix's mean is unbiased. Fixed point in 32 bits, so the
// sequence is exact at any index and identical on both backends.
RAIO_FN vec2 progressive_offset(uint pixel, uint sample_index, uint seed) {
  uint rotation = pcg_hash(pixel ^ pcg_hash(seed ^ 0x5bd1e995u));
  uint rx = pcg_hash(rotation);
  uint ry = pcg_hash(rx);
  uint x = rx + sample_index * 3242174889u;  // 2^32 / 1.32471795724 (plastic number)
  uint y = ry + sample_index * 2447445414u;  // 2^32 / 1.32471795724^2
  return vec2(float(x >> 8u) * (1.0f / 16777216.0f), float(y >> 8u) * (1.0f / 16777216.0f));
}

RAIO_NAMESPACE_END
#endif
