// The shading formulas, written once over lane types (ISPC's "varying", Dr.Jit's arrays):
// lane_float, lane_vec3, lane_int and lane_bool are float, vec3, int and bool for GLSL and for
// the C++ scalar path (portable.h), and 16-lane SIMD types where cpu/cpu_shade_avx512.cpp
// includes this file a second time, inside its own namespace, with RAIO_SHADING_LANES defined.
// So every lane-dependent choice is a RAIO_SELECT(condition, if_true, if_false), never an `if`
// (uniform data such as a light's type may still branch), and every operation is one the SIMD
// types do exactly as GLM and the GLSL kernels do (same operands, same order, no contraction):
// the three backends compute the same bits.
#if !defined(RAIO_SHADING_H) || defined(RAIO_SHADING_LANES)
#ifndef RAIO_SHADING_LANES
#define RAIO_SHADING_H
#include "layout.h"
#include "phong.h"
#include "ray_offset.h"
#include "traverse.h"
RAIO_NAMESPACE_BEGIN
#endif

// The camera ray through image-plane position (x, y), in pixels (camera_ray.h).
RAIO_FN void camera_ray_at(RAIO_IN(Camera) cam, lane_float x, lane_float y, RAIO_OUT(lane_vec3) origin,
                           RAIO_OUT(lane_vec3) dir) {
  lane_vec3 on_plane = lane_vec3(cam.p0) + lane_vec3(cam.du) * x + lane_vec3(cam.dv) * y;
  if (cam.projection == RAIO_CAMERA_ORTHOGRAPHIC) {
    origin = on_plane;
    dir = lane_vec3(cam.forward);
  } else {
    origin = lane_vec3(cam.eye);
    dir = normalize(on_plane - lane_vec3(cam.eye));
  }
}

// Wachter & Binder's offset of one coordinate (ray_offset.h).
RAIO_FN lane_float offset_component(lane_float p, lane_float n) {
  // A normal that is not finite (inf/NaN out of absurd vertex data) moves nothing: converting
  // it to int would be undefined on the host. The select comes before the conversion, as both
  // sides of a RAIO_SELECT are computed: int(256 * 0) = 0 where abs(n) <= 2 fails.
  lane_int of_i = lane_int(RAIO_OFFSET_INT_SCALE * RAIO_SELECT(abs(n) <= 2.0f, n, lane_float(0.0f)));
  // The ulp step is added to the bits as unsigned: a negative denormal's bits (0x800000xx) plus
  // a negative step overflow a signed int (undefined on the host, found by fuzzing); that sum
  // is discarded below for |p| < RAIO_OFFSET_ORIGIN, but it is still computed. Unsigned wraps
  // in C++ and GLSL alike, to the same bits.
  lane_uint step = lane_uint(RAIO_SELECT(p < 0.0f, -of_i, of_i));
  lane_float p_i = uintBitsToFloat(floatBitsToUint(p) + step);
  return RAIO_SELECT(abs(p) < RAIO_OFFSET_ORIGIN, p + RAIO_OFFSET_FLOAT_SCALE * n, p_i);
}

// n: unit geometric normal on the side the new ray leaves from.
RAIO_FN lane_vec3 offset_ray_origin(lane_vec3 p, lane_vec3 n) {
  return lane_vec3(offset_component(p.x, n.x), offset_component(p.y, n.y), offset_component(p.z, n.z));
}

// The Phong BRDF of phong.h: kd diffuse albedo, ks lobe weight, s shininess; wi towards the
// light, wo towards the viewer, n the unit shading normal.
RAIO_FN lane_vec3 phong_brdf(lane_vec3 kd, lane_vec3 ks, lane_float s, lane_vec3 n, lane_vec3 wi, lane_vec3 wo) {
  lane_vec3 f = kd * (1.0f / RAIO_PI);
  lane_float c = dot(reflect(-wi, n), wo);
  lane_bool lobe = c > 0.0f && (ks.x > 0.0f || ks.y > 0.0f || ks.z > 0.0f);
  if (RAIO_ANY(lobe)) {
    // The paper skips pow() at shininess 1, and so do we: c^1 is c exactly. exact_pow
    // (exact_pow.h), not a driver's pow(), so every device computes the same bits; its lane
    // form evaluates only lanes with c > 0, the others are selected away. The lobe's
    // normalization as a product with a folded constant: a division by a constant is rounded
    // differently by lavapipe than by the CPU (seen at shininess 1), a product is the same
    // everywhere.
    f = RAIO_SELECT(lobe, f + ks * ((s + 2.0f) * (0.5f / RAIO_PI) * RAIO_SELECT(s == 1.0f, c, exact_pow(c, s))), f);
  }
  return f;
}

// Incident light at p: direction towards the light, distance to it (3e38 for directional
// lights) and irradiance on a surface facing it (before the cosine). The light is the same for
// every lane.
RAIO_FN lane_vec3 light_incident(RAIO_IN(Light) l, lane_vec3 p, RAIO_OUT(lane_vec3) wi, RAIO_OUT(lane_float) dist) {
  if (l.type == RAIO_LIGHT_DIRECTIONAL) {
    wi = lane_vec3(-l.direction);
    dist = lane_float(3.0e38f);
    return lane_vec3(l.intensity);
  }
  lane_vec3 d = lane_vec3(l.position) - p;
  lane_float d2 = dot(d, d);
  dist = sqrt(d2);
  wi = d / dist;
  lane_float atten = 1.0f / d2;
  if (l.range > 0.0f) {
    // KHR_lights_punctual's recommended window: smooth cut-off at range.
    lane_float r = dist / l.range;
    lane_float r4 = r * r * r * r;
    atten *= clamp(1.0f - r4, 0.0f, 1.0f);
  }
  if (l.type == RAIO_LIGHT_SPOT) {
    lane_float cd = dot(lane_vec3(l.direction), -wi);
    lane_float t = clamp((cd - l.cos_outer) / lane_float(max(l.cos_inner - l.cos_outer, 1e-4f)), 0.0f, 1.0f);
    atten *= t * t;
  }
  return lane_vec3(l.intensity) * atten;
}

// The hit point of barycentrics (u, v) on triangle (v0, v1, v2) and its unit geometric normal
// on the side the ray (direction dir) came from. The barycentric position, not origin + t dir:
// its error does not grow with the distance the ray travelled (Wachter & Binder).
RAIO_FN lane_vec3 hit_geometry(lane_vec3 v0, lane_vec3 v1, lane_vec3 v2, lane_float u, lane_float v, lane_vec3 dir,
                               RAIO_OUT(lane_vec3) ng) {
  lane_float w = 1.0f - u - v;
  lane_vec3 n = normalize(cross(v1 - v0, v2 - v0));
  ng = RAIO_SELECT(dot(n, dir) > 0.0f, -n, n);
  return v0 * w + v1 * u + v2 * v;
}

// The interpolated vertex normal (n0, n1, n2 at barycentrics u, v), unit length and in ng's
// hemisphere; ng where it has no length.
RAIO_FN lane_vec3 shading_normal(lane_vec3 n0, lane_vec3 n1, lane_vec3 n2, lane_float u, lane_float v, lane_vec3 ng) {
  lane_float w = 1.0f - u - v;
  lane_vec3 ns = n0 * w + n1 * u + n2 * v;
  lane_float len2 = dot(ns, ns);
  lane_vec3 unit = ns * inversesqrt(len2);
  return RAIO_SELECT(len2 > 0.0f, RAIO_SELECT(dot(unit, ng) < 0.0f, -unit, unit), ng);
}

// The shadow ray from surface point p (normals ng, ns) towards light l for a path of the given
// throughput arriving along dir, with the radiance it carries if unblocked: tmax 0 and
// radiance 0 when the light is behind the surface or adds nothing (origin p, direction +z).
RAIO_FN void shadow_ray(RAIO_IN(Light) l, lane_vec3 p, lane_vec3 ng, lane_vec3 ns, lane_vec3 dir, lane_vec3 throughput,
                        lane_vec3 kd, lane_vec3 ks, lane_float shininess, RAIO_OUT(lane_vec3) origin,
                        RAIO_OUT(lane_vec3) sdir, RAIO_OUT(lane_float) tmax, RAIO_OUT(lane_vec3) radiance) {
  lane_vec3 wi;
  lane_float dist;
  lane_vec3 e = light_incident(l, p, wi, dist);
  lane_float cos_s = dot(ns, wi);
  // The rejections in this form (not their negation), so a NaN lane is kept as the scalar
  // code has always kept it.
  lane_bool lit = !(cos_s <= 0.0f || dot(ng, wi) <= 0.0f);
  lane_vec3 rad = throughput * phong_brdf(kd, ks, shininess, ns, wi, -dir) * e * cos_s;
  // Below 1e-30 counts as nothing: a GPU flushes denormals to zero (lavapipe does), a CPU
  // keeps them, and a tested-or-not shadow ray would then differ between backends (a metal's
  // lobe pow(c, 1000) underflows there).
  lit = lit && !(rad.x <= 1.0e-30f && rad.y <= 1.0e-30f && rad.z <= 1.0e-30f);
  origin = RAIO_SELECT(lit, offset_ray_origin(p, ng), p);
  sdir = RAIO_SELECT(lit, wi, lane_vec3(0.0f, 0.0f, 1.0f));
  // Stop short of a point light by a relative margin: nothing lies behind it that matters.
  lane_float reach = (l.type == RAIO_LIGHT_DIRECTIONAL) ? lane_float(RAIO_FAR) : dist * 0.9999f;
  tmax = RAIO_SELECT(lit, reach, lane_float(0.0f));
  radiance = RAIO_SELECT(lit, rad, lane_vec3(0.0f));
}

#ifndef RAIO_SHADING_LANES
// The record form the shading tests and callers with a Material at hand use.
RAIO_FN vec3 phong_brdf(RAIO_IN(Material) m, vec3 n, vec3 wi, vec3 wo) {
  return phong_brdf(m.diffuse, m.specular, m.shininess, n, wi, wo);
}
RAIO_NAMESPACE_END
#endif
#endif
