// Ray/triangle tests. The default is watertight (Woop, Benthin & Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2013): edge functions are evaluated in a ray-aligned shear
// space, so a ray through a shared edge or vertex is never lost between two triangles. The
// paper's Moller-Trumbore with its absolute EPSILON stays selectable so its failures can be
// shown and counted.
#ifndef RAIO_TRIANGLE_INTERSECT_H
#define RAIO_TRIANGLE_INTERSECT_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// Per-ray constants of the watertight test, computed once per ray. The paper's permutation
// (kx, ky, kz) and shear (sx, sy, sz) are folded into three row vectors, so a vertex is
// transformed by dot products instead of indexing a vector with a runtime index (a switch in
// GLM, a private-memory array on many GPU compilers). The rows hold only 1, -s and 0, so
// a.x * r.x + a.y * r.y + a.z * r.z rounds exactly as a[kx] - sx * a[kz] does: adding an
// exact zero changes nothing, and the test stays watertight.
struct WatertightRay {
  vec3 row_x;  // e_kx - sx e_kz
  vec3 row_y;  // e_ky - sy e_kz
  vec3 row_z;  // sz e_kz
};

RAIO_FN vec3 unit_axis(int k) { return vec3(k == 0 ? 1.0f : 0.0f, k == 1 ? 1.0f : 0.0f, k == 2 ? 1.0f : 0.0f); }

RAIO_FN WatertightRay watertight_setup(vec3 dir) {
  vec3 a = abs(dir);
  int kz = (a.x > a.y) ? ((a.x > a.z) ? 0 : 2) : ((a.y > a.z) ? 1 : 2);
  int kx = (kz + 1) % 3;
  int ky = (kx + 1) % 3;
  float dz = (kz == 0) ? dir.x : ((kz == 1) ? dir.y : dir.z);
  // Swap to preserve winding, so the sign of the determinant still says front or back.
  if (dz < 0.0f) {
    int tmp = kx;
    kx = ky;
    ky = tmp;
  }
  float dx = (kx == 0) ? dir.x : ((kx == 1) ? dir.y : dir.z);
  float dy = (ky == 0) ? dir.x : ((ky == 1) ? dir.y : dir.z);
  vec3 ez = unit_axis(kz);
  WatertightRay r;
  r.row_x = unit_axis(kx) - (dx / dz) * ez;
  r.row_y = unit_axis(ky) - (dy / dz) * ez;
  r.row_z = (1.0f / dz) * ez;
  return r;
}

RAIO_FN float shear_dot(vec3 a, vec3 row) {
  RAIO_PRECISE float s = a.x * row.x + a.y * row.y + a.z * row.z;
  return s;
}

// tuv receives (t, u, v) with u, v the weights of v1 and v2. Hits with 0 < t < tmax count.
RAIO_FN bool intersect_watertight(RAIO_IN(WatertightRay) r, vec3 org, vec3 v0, vec3 v1, vec3 v2,
                                  float tmax, RAIO_OUT(vec3) tuv) {
  RAIO_PRECISE vec3 a = v0 - org;
  RAIO_PRECISE vec3 b = v1 - org;
  RAIO_PRECISE vec3 c = v2 - org;
  float ax = shear_dot(a, r.row_x);
  float ay = shear_dot(a, r.row_y);
  float bx = shear_dot(b, r.row_x);
  float by = shear_dot(b, r.row_y);
  float cx = shear_dot(c, r.row_x);
  float cy = shear_dot(c, r.row_y);
  // Each edge function is a difference of two rounded products; with contraction off (C++
  // -ffp-contract=off, GLSL precise) the edge shared by two triangles gives the same value
  // with opposite sign in both, which is what makes the test watertight.
  RAIO_PRECISE float eu = cx * by - cy * bx;
  RAIO_PRECISE float ev = ax * cy - ay * cx;
  RAIO_PRECISE float ew = bx * ay - by * ax;
  if ((eu < 0.0f || ev < 0.0f || ew < 0.0f) && (eu > 0.0f || ev > 0.0f || ew > 0.0f)) return false;
  RAIO_PRECISE float det = eu + ev + ew;
  if (det == 0.0f) return false;
  float az = shear_dot(a, r.row_z);
  float bz = shear_dot(b, r.row_z);
  float cz = shear_dot(c, r.row_z);
  RAIO_PRECISE float tt = eu * az + ev * bz + ew * cz;
  // Compare t against (0, tmax) without dividing: multiply through by |det|.
  float sgn = (det < 0.0f) ? -1.0f : 1.0f;
  float ts = tt * sgn;
  float ds = det * sgn;
  if (ts <= 0.0f || ts >= tmax * ds) return false;
  float inv = 1.0f / det;
  tuv = vec3(tt * inv, ev * inv, ew * inv);
  return tuv.x > 0.0f && tuv.x < tmax;
}

// The paper's section 5.2 test, kept as written there: absolute thresholds on the determinant
// and the barycentrics, which lose small or grazing triangles and double-count edges.
RAIO_CONST float RAIO_MT_EPSILON = 0.001f;
RAIO_CONST float RAIO_MT_EPSILON2 = 0.0001f;

RAIO_FN bool intersect_mt_epsilon(vec3 org, vec3 dir, vec3 v0, vec3 v1, vec3 v2, float tmax,
                                  RAIO_OUT(vec3) tuv) {
  vec3 e1 = v1 - v0;
  vec3 e2 = v2 - v0;
  vec3 pvec = cross(dir, e2);
  float det = dot(e1, pvec);
  if (abs(det) < RAIO_MT_EPSILON) return false;
  float inv = 1.0f / det;
  vec3 tvec = org - v0;
  float u = dot(tvec, pvec) * inv;
  vec3 qvec = cross(tvec, e1);
  float v = dot(dir, qvec) * inv;
  float t = dot(e2, qvec) * inv;
  if (u >= -RAIO_MT_EPSILON2 && v >= -RAIO_MT_EPSILON2 && (u + v) <= 1.0f + RAIO_MT_EPSILON2 &&
      t < tmax && t > 0.0f) {
    tuv = vec3(t, u, v);
    return true;
  }
  return false;
}

RAIO_NAMESPACE_END
#endif
