// The shared watertight test (kernels/shared/triangle_intersect.h, intersect_watertight) run on
// four triangles at once with SSE2 (baseline x86-64). Every lane performs the scalar code's
// float operations in the same order (no FMA exists in SSE2, and none is asked for), and every
// reject condition is written in the scalar code's own form (x <= 0 || x >= y rather than its
// negation), so NaN lanes, signed zeros and every rounded value come out exactly as there.
// What is left to the caller is per candidate lane and rare: re-checking tmax if the query's
// bound has dropped since (list_closest lowers it triangle by triangle), hit_in_box, and the
// tie rule.
#pragma once
#include <emmintrin.h>

#include "cpu_accel_layout.h"
#include "kernels/shared/triangle_intersect.h"

namespace raio::cpu {

// The per-ray constants, broadcast: origin and the three shear rows of WatertightRay.
struct RayTri4 {
  __m128 o[3];
  __m128 rx[3], ry[3], rz[3];
};

inline RayTri4 ray_tri4(glm::vec3 org, const gpu::WatertightRay& wr) {
  RayTri4 r;
  for (int a = 0; a < 3; ++a) {
    r.o[a] = _mm_set1_ps(org[a]);
    r.rx[a] = _mm_set1_ps(wr.row_x[a]);
    r.ry[a] = _mm_set1_ps(wr.row_y[a]);
    r.rz[a] = _mm_set1_ps(wr.row_z[a]);
  }
  return r;
}

// Lane results, valid where the returned mask has its bit set.
struct Tri4Hits {
  alignas(16) float t[4];
  alignas(16) float u[4];
  alignas(16) float v[4];
  alignas(16) float ts[4];  // t * |det| and |det|: what the tmax re-check compares
  alignas(16) float ds[4];
};

// shear_dot: a.x * row.x + a.y * row.y + a.z * row.z, left to right.
inline __m128 shear_dot4(const __m128 a[3], const __m128 row[3]) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a[0], row[0]), _mm_mul_ps(a[1], row[1])), _mm_mul_ps(a[2], row[2]));
}

// Bit k set iff intersect_watertight(wr, org, lane k's vertices, tmax) returns true.
inline int intersect_tri4(const Tri4& g, const RayTri4& r, float tmax, Tri4Hits& out) {
  const __m128 zero = _mm_setzero_ps();
  __m128 a[3], b[3], c[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = _mm_sub_ps(_mm_load_ps(g.v[k]), r.o[k]);
    b[k] = _mm_sub_ps(_mm_load_ps(g.v[3 + k]), r.o[k]);
    c[k] = _mm_sub_ps(_mm_load_ps(g.v[6 + k]), r.o[k]);
  }
  __m128 ax = shear_dot4(a, r.rx), ay = shear_dot4(a, r.ry);
  __m128 bx = shear_dot4(b, r.rx), by = shear_dot4(b, r.ry);
  __m128 cx = shear_dot4(c, r.rx), cy = shear_dot4(c, r.ry);
  __m128 eu = _mm_sub_ps(_mm_mul_ps(cx, by), _mm_mul_ps(cy, bx));
  __m128 ev = _mm_sub_ps(_mm_mul_ps(ax, cy), _mm_mul_ps(ay, cx));
  __m128 ew = _mm_sub_ps(_mm_mul_ps(bx, ay), _mm_mul_ps(by, ax));
  __m128 any_neg = _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(eu, zero), _mm_cmplt_ps(ev, zero)), _mm_cmplt_ps(ew, zero));
  __m128 any_pos = _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(eu, zero), _mm_cmpgt_ps(ev, zero)), _mm_cmpgt_ps(ew, zero));
  __m128 reject = _mm_and_ps(any_neg, any_pos);
  // Padding lanes (prim == kNoPrim) never hit.
  __m128 pad = _mm_castsi128_ps(
      _mm_cmpeq_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(g.prim)), _mm_set1_epi32(-1)));
  reject = _mm_or_ps(reject, pad);
  if (_mm_movemask_ps(reject) == 0xf) return 0;
  __m128 det = _mm_add_ps(_mm_add_ps(eu, ev), ew);
  reject = _mm_or_ps(reject, _mm_cmpeq_ps(det, zero));
  __m128 az = shear_dot4(a, r.rz), bz = shear_dot4(b, r.rz), cz = shear_dot4(c, r.rz);
  __m128 tt = _mm_add_ps(_mm_add_ps(_mm_mul_ps(eu, az), _mm_mul_ps(ev, bz)), _mm_mul_ps(ew, cz));
  // sgn = det < 0 ? -1 : 1; multiplying by it is exact, the same as flipping the sign bit.
  __m128 sign = _mm_and_ps(_mm_cmplt_ps(det, zero), _mm_set1_ps(-0.0f));
  __m128 ts = _mm_xor_ps(tt, sign);
  __m128 ds = _mm_xor_ps(det, sign);
  __m128 tm = _mm_set1_ps(tmax);
  reject = _mm_or_ps(reject, _mm_or_ps(_mm_cmple_ps(ts, zero), _mm_cmpge_ps(ts, _mm_mul_ps(tm, ds))));
  int rej = _mm_movemask_ps(reject);
  if (rej == 0xf) return 0;
  __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), det);
  __m128 t = _mm_mul_ps(tt, inv);
  __m128 accept = _mm_and_ps(_mm_cmpgt_ps(t, zero), _mm_cmplt_ps(t, tm));
  _mm_store_ps(out.t, t);
  _mm_store_ps(out.u, _mm_mul_ps(ev, inv));
  _mm_store_ps(out.v, _mm_mul_ps(ew, inv));
  _mm_store_ps(out.ts, ts);
  _mm_store_ps(out.ds, ds);
  return _mm_movemask_ps(accept) & ~rej;
}

}  // namespace raio::cpu
