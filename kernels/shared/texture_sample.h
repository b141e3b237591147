// Texture sampling shared by both backends: every texture of a scene lives in one pool of
// 32-bit words (RGBA8 texels, or three float words per texel for environments), addressed by
// TextureRef, so the Vulkan kernels need one texel-buffer binding and no descriptor indexing.
// Wrap modes, NEAREST/LINEAR filters and mip selection follow glTF 2.0's sampler (OpenGL's
// rules); the level comes from the ray cone (shared/shading_inputs.h). Only +, *, /, floor
// and integer operations are used, so the CPU and lavapipe compute the same bits.
#ifndef RAIO_TEXTURE_SAMPLE_H
#define RAIO_TEXTURE_SAMPLE_H
#include "layout.h"
#include "scene_access.h"

RAIO_NAMESPACE_BEGIN

// The pool's first words: the sRGB-to-linear value of each 8-bit code (as float bits), so the
// decode is a table lookup, exact and the same on both backends (pbrt does the same).
RAIO_CONST uint RAIO_SRGB_TABLE_WORDS = 256u;

// log2 of x > 0 from its exponent bits and the series 2 artanh(t), t = (m - 1) / (m + 1) of
// the mantissa m in [1, 2) (|error| < 2e-6, plenty for a level of detail); +-100 outside
// (1e-30, 1e30), NaN included.
RAIO_FN float lod_log2(float x) {
  if (!(x > 1.0e-30f)) return -100.0f;
  if (!(x < 1.0e30f)) return 100.0f;
  uint b = floatBitsToUint(x);
  float e = float(int((b >> 23u) & 255u) - 127);
  float m = uintBitsToFloat((b & 0x007fffffu) | 0x3f800000u);
  float t = (m - 1.0f) / (m + 1.0f);
  float t2 = t * t;
  float s = t * (2.0f + t2 * (0.6666667f + t2 * (0.4f + t2 * (0.2857143f + t2 * 0.2222222f))));
  return e + s * 1.442695f;
}

// A texture coordinate reduced to one period, so texel indices stay small integers: [0, 1]
// for REPEAT, [0, 2] for MIRRORED_REPEAT, [-1, 2] for CLAMP_TO_EDGE. NaN, infinities and
// coordinates beyond 1e6 (where float has no fraction left to sample) read as 0.
RAIO_FN float reduce_coord(float u, uint mode) {
  if (!(abs(u) < 1.0e6f)) u = 0.0f;
  if (mode == RAIO_WRAP_CLAMP) return clamp(u, -1.0f, 2.0f);
  if (mode == RAIO_WRAP_MIRROR) return u - 2.0f * floor(u * 0.5f);
  return u - floor(u);
}

// Texel index on an axis of n texels for an index i that reduce_coord bounds to [-n-1, 2n].
RAIO_FN int wrap_index(int i, int n, uint mode) {
  if (mode == RAIO_WRAP_CLAMP) return clamp(i, 0, n - 1);
  if (mode == RAIO_WRAP_MIRROR) {
    int p = 2 * n;
    int k = (i < 0) ? i + p : ((i >= p) ? i - p : i);
    return (k < n) ? k : p - 1 - k;
  }
  return (i < 0) ? i + n : ((i >= n) ? i - n : i);
}

RAIO_FN float srgb_decode(RAIO_SCENE_PARAMS uint code) { return uintBitsToFloat(RAIO_POOL_WORD(code)); }

// Texel (x, y) of the level whose first word is `first` and whose width is w.
RAIO_FN vec4 fetch_texel(RAIO_SCENE_PARAMS uint first, uint w, int x, int y, uint sampling) {
  uint i = uint(y) * w + uint(x);
  if ((sampling & RAIO_SAMPLER_FLOAT3) != 0u) {
    uint k = first + 3u * i;
    return vec4(uintBitsToFloat(RAIO_POOL_WORD(k)), uintBitsToFloat(RAIO_POOL_WORD(k + 1u)),
                uintBitsToFloat(RAIO_POOL_WORD(k + 2u)), 1.0f);
  }
  uint t = RAIO_POOL_WORD(first + i);
  uint r = t & 255u;
  uint g = (t >> 8u) & 255u;
  uint b = (t >> 16u) & 255u;
  // Products with the folded 1/255, not divisions by 255: lavapipe rounds a division by a
  // constant differently from the CPU, a product is the same on both.
  float a = float(t >> 24u) * (1.0f / 255.0f);
  if ((sampling & RAIO_SAMPLER_SRGB) != 0u)
    return vec4(srgb_decode(RAIO_SCENE_ARGS r), srgb_decode(RAIO_SCENE_ARGS g), srgb_decode(RAIO_SCENE_ARGS b), a);
  return vec4(float(r) * (1.0f / 255.0f), float(g) * (1.0f / 255.0f), float(b) * (1.0f / 255.0f), a);
}

// One mip level, NEAREST or bilinear, texel centres at half-integers (glTF/OpenGL convention;
// v = 0 is the image's first row).
RAIO_FN vec4 sample_level(RAIO_SCENE_PARAMS RAIO_IN(TextureRef) t, uint level, vec2 uv, bool linear) {
  uint w = t.size & 0xffffu;
  uint h = t.size >> 16u;
  uint first = t.offset;
  uint words = ((t.sampling & RAIO_SAMPLER_FLOAT3) != 0u) ? 3u : 1u;
  for (uint k = 0u; k < level; ++k) {
    first += words * w * h;
    w = max(w >> 1u, 1u);
    h = max(h >> 1u, 1u);
  }
  uint ms = t.sampling & 3u;
  uint mt = (t.sampling >> RAIO_SAMPLER_WRAP_T_SHIFT) & 3u;
  float u = reduce_coord(uv.x, ms);
  float v = reduce_coord(uv.y, mt);
  int iw = int(w);
  int ih = int(h);
  int x0, x1, y0, y1;
  float ax = 0.0f;
  float ay = 0.0f;
  if (!linear) {
    x0 = wrap_index(int(floor(u * float(w))), iw, ms);
    y0 = wrap_index(int(floor(v * float(h))), ih, mt);
    x1 = x0;
    y1 = y0;
  } else {
    float x = u * float(w) - 0.5f;
    float y = v * float(h) - 0.5f;
    float fx = floor(x);
    float fy = floor(y);
    ax = x - fx;
    ay = y - fy;
    x0 = wrap_index(int(fx), iw, ms);
    x1 = wrap_index(int(fx) + 1, iw, ms);
    y0 = wrap_index(int(fy), ih, mt);
    y1 = wrap_index(int(fy) + 1, ih, mt);
  }
  // Rows in a loop rather than four fetches written out: lavapipe inlines every call, and
  // the shade kernel samples up to five textures at two levels each.
  int rows = linear ? 2 : 1;
  vec4 acc = vec4(0.0f);
  for (int j = 0; j < rows; ++j) {
    int y = (j == 0) ? y0 : y1;
    float wy = linear ? ((j == 0) ? 1.0f - ay : ay) : 1.0f;
    vec4 row = fetch_texel(RAIO_SCENE_ARGS first, w, x0, y, t.sampling);
    if (linear) row = row * (1.0f - ax) + fetch_texel(RAIO_SCENE_ARGS first, w, x1, y, t.sampling) * ax;
    acc += row * wy;
  }
  return acc;
}

// Texture ref_index at texture coordinates uvs (set 0 in xy, set 1 in zw) with the hit's
// level of detail per set (log2 of the footprint in texture-coordinate units; the texture's
// own size is TextureRef.lod_bias). lambda <= 0 magnifies (magFilter); above, minFilter picks
// no mip (level 0), the nearest level or a blend of the two nearest.
RAIO_FN vec4 sample_texture(RAIO_SCENE_PARAMS uint ref_index, vec4 uvs, vec2 lods) {
  TextureRef t = RAIO_TEXTURE_REF(ref_index);
  vec2 uv0 = (t.texcoord == 1u) ? vec2(uvs.z, uvs.w) : vec2(uvs.x, uvs.y);
  vec3 h = vec3(uv0.x, uv0.y, 1.0f);
  vec2 uv = vec2(dot(t.row0, h), dot(t.row1, h));
  float lambda = ((t.texcoord == 1u) ? lods.y : lods.x) + t.lod_bias;
  uint s = t.sampling;
  // One or two levels and their weights, then one loop (one inlined sample_level).
  uint level = 0u;
  int count = 1;
  float f = 0.0f;
  bool lin = (s & RAIO_SAMPLER_MIN_LINEAR) != 0u;
  if (lambda <= 0.0f) {
    lin = (s & RAIO_SAMPLER_MAG_LINEAR) != 0u;
  } else if ((s & (RAIO_SAMPLER_MIP_NEAREST | RAIO_SAMPLER_MIP_LINEAR)) != 0u && t.levels > 1u) {
    float l = min(lambda, float(t.levels - 1u));
    if ((s & RAIO_SAMPLER_MIP_NEAREST) != 0u) {
      level = uint(floor(l + 0.5f));
    } else {
      float l0 = floor(l);
      f = l - l0;
      level = uint(l0);
      count = (f > 0.0f) ? 2 : 1;
    }
  }
  vec4 acc = vec4(0.0f);
  for (int k = 0; k < count; ++k) {
    float wk = (count == 1) ? 1.0f : ((k == 0) ? 1.0f - f : f);
    acc += sample_level(RAIO_SCENE_ARGS t, level + uint(k), uv, lin) * wk;
  }
  return acc;
}

RAIO_NAMESPACE_END
#endif
