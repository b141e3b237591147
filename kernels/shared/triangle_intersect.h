// Ray/triangle tests. The default is watertight (Woop, Benthin & Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2013): edge functions are evaluated in a ray-aligned shear
// space, so a ray through a shared edge or vertex is never lost between two triangles. The
// paper's Moller-Trumbore with its absolute EPSILON stays selectable so its failures can be
// shown and counted.
#ifndef RAIO_TRIANGLE_INTERSECT_H
#define RAIO_TRIANGLE_INTERSECT_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

// Per-ray constants of the watertight test, computed once per ray.
struct WatertightRay {
  int kx;
  int ky;
  int kz;
  float sx;
  float sy;
  float sz;
};

RAIO_FN WatertightRay watertight_setup(vec3 dir) {
  WatertightRay r;
  vec3 a = abs(dir);
  r.kz = (a.x > a.y) ? ((a.x > a.z) ? 0 : 2) : ((a.y > a.z) ? 1 : 2);
  r.kx = (r.kz + 1) % 3;
  r.ky = (r.kx + 1) % 3;
  // Swap to preserve winding, so the sign of the determinant still says front or back.
  if (dir[r.kz] < 0.0f) {
    int tmp = r.kx;
    r.kx = r.ky;
    r.ky = tmp;
  }
  r.sx = dir[r.kx] / dir[r.kz];
  r.sy = dir[r.ky] / dir[r.kz];
  r.sz = 1.0f / dir[r.kz];
  return r;
}

// tuv receives (t, u, v) with u, v the weights of v1 and v2. Hits with 0 < t < tmax count.
RAIO_FN bool intersect_watertight(RAIO_IN(WatertightRay) r, vec3 org, vec3 v0, vec3 v1, vec3 v2,
                                  float tmax, RAIO_OUT(vec3) tuv) {
  RAIO_PRECISE vec3 a = v0 - org;
  RAIO_PRECISE vec3 b = v1 - org;
  RAIO_PRECISE vec3 c = v2 - org;
  RAIO_PRECISE float ax = a[r.kx] - r.sx * a[r.kz];
  RAIO_PRECISE float ay = a[r.ky] - r.sy * a[r.kz];
  RAIO_PRECISE float bx = b[r.kx] - r.sx * b[r.kz];
  RAIO_PRECISE float by = b[r.ky] - r.sy * b[r.kz];
  RAIO_PRECISE float cx = c[r.kx] - r.sx * c[r.kz];
  RAIO_PRECISE float cy = c[r.ky] - r.sy * c[r.kz];
  // Each edge function is a difference of two rounded products; with contraction off (C++
  // -ffp-contract=off, GLSL precise) the edge shared by two triangles gives the same value
  // with opposite sign in both, which is what makes the test watertight.
  RAIO_PRECISE float eu = cx * by - cy * bx;
  RAIO_PRECISE float ev = ax * cy - ay * cx;
  RAIO_PRECISE float ew = bx * ay - by * ax;
  if ((eu < 0.0f || ev < 0.0f || ew < 0.0f) && (eu > 0.0f || ev > 0.0f || ew > 0.0f)) return false;
  RAIO_PRECISE float det = eu + ev + ew;
  if (det == 0.0f) return false;
  RAIO_PRECISE float az = r.sz * a[r.kz];
  RAIO_PRECISE float bz = r.sz * b[r.kz];
  RAIO_PRECISE float cz = r.sz * c[r.kz];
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
