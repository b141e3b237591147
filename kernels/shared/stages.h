// The body of each stream stage for one item. The CPU backend calls these in its parallel
// loops and the GLSL kernels call them once per invocation, so the two backends run the same
// formulas and can differ only by rounding.
#ifndef RAIO_STAGES_H
#define RAIO_STAGES_H
#include "camera_ray.h"
#include "exact_div.h"
#include "layout.h"
#include "phong.h"
#include "ray_offset.h"
#include "rng.h"
#include "scene_access.h"
#include "shading.h"
#include "traverse.h"

RAIO_NAMESPACE_BEGIN

// raygen: camera ray for tile-local index `local` of the current sample.
RAIO_FN RayItem raygen_item(RAIO_IN(FrameParams) fp, RAIO_IN(Camera) cam, uint local) {
  uint pixel = fp.tile_offset + local;
  uint state = rng_seed(pixel, fp.sample_index, fp.seed);
  vec2 off = sample_offset(fp.sample_index, fp.spp, state);
  uvec2 row_col = exact_divmod(pixel, fp.width);
  vec2 px = vec2(float(row_col.y), float(row_col.x)) + off;
  RayItem r;
  camera_ray(cam, px, r.origin, r.dir);
  r.tmax = RAIO_FAR;
  r.pixel = pixel;
  r.throughput = vec3(1.0f);
  r.depth = 0u;
  return r;
}

// What shade knows about a hit point.
struct SurfacePoint {
  vec3 p;
  vec3 ng;  // unit geometric normal, on the side the ray came from
  vec3 ns;  // unit shading normal, same hemisphere as ng
  uint material;
  uint id;
};

RAIO_FN SurfacePoint surface_at(RAIO_SCENE_PARAMS RAIO_IN(FrameParams) fp, RAIO_IN(RayItem) ray,
                                RAIO_IN(HitItem) hit) {
  Triangle tri = RAIO_TRIANGLE(hit.prim);
  SurfacePoint s;
  s.p = hit_geometry(tri.v0, tri.v1, tri.v2, hit.u, hit.v, ray.dir, s.ng);
  s.ns = s.ng;
  if ((fp.flags & RAIO_FLAG_HAS_NORMALS) != 0u) {
    TriangleNormals tn = RAIO_NORMALS(tri.id);
    s.ns = shading_normal(tn.n0, tn.n1, tn.n2, hit.u, hit.v, s.ng);
  }
  s.material = tri.material;
  s.id = tri.id;
  return s;
}

// Radiance a surface emits towards the viewer without any light: the paper's ambient term.
RAIO_FN vec3 shade_ambient(RAIO_SCENE_PARAMS RAIO_IN(FrameParams) fp, RAIO_IN(RayItem) ray,
                           RAIO_IN(SurfacePoint) s) {
  return ray.throughput * RAIO_MATERIAL(s.material).ambient * fp.ambient;
}

// The shadow ray towards light li, carrying the radiance it adds if unblocked. A light
// below the surface gives an empty item (radiance 0, tmax 0) that occlude skips.
RAIO_FN ShadowItem shadow_item(RAIO_SCENE_PARAMS RAIO_IN(RayItem) ray, RAIO_IN(SurfacePoint) s,
                               uint li) {
  ShadowItem sh;
  sh.pixel = ray.pixel;
  sh.pad = 0u;
  Material m = RAIO_MATERIAL(s.material);
  shadow_ray(RAIO_LIGHT(li), s.p, s.ng, s.ns, ray.dir, ray.throughput, m.diffuse, m.specular, m.shininess, sh.origin,
             sh.dir, sh.tmax, sh.radiance);
  return sh;
}

// The mirror ray leaving s, if the material reflects and depth allows. Returns false when
// the path ends here.
RAIO_FN bool reflection_item(RAIO_SCENE_PARAMS RAIO_IN(FrameParams) fp, RAIO_IN(RayItem) ray,
                             RAIO_IN(SurfacePoint) s, RAIO_OUT(RayItem) next) {
  vec3 m = RAIO_MATERIAL(s.material).mirror;
  next = ray;
  if (ray.depth >= fp.max_depth || (m.x <= 0.0f && m.y <= 0.0f && m.z <= 0.0f)) return false;
  vec3 d = reflect(ray.dir, s.ns);
  // An interpolated normal can send the mirror ray into the surface; fall back to ng.
  if (dot(d, s.ng) <= 0.0f) d = reflect(ray.dir, s.ng);
  next.origin = offset_ray_origin(s.p, s.ng);
  next.dir = normalize(d);
  next.tmax = RAIO_FAR;
  next.throughput = ray.throughput * m;
  next.depth = ray.depth + 1u;
  return true;
}

RAIO_FN AovItem aov_item(RAIO_SCENE_PARAMS RAIO_IN(HitItem) hit,
                         RAIO_IN(SurfacePoint) s) {
  AovItem a;
  a.depth = hit.t;
  a.primid = s.id;
  a.normal = s.ns;
  a.albedo = RAIO_MATERIAL(s.material).diffuse;
  return a;
}

RAIO_FN AovItem aov_miss() {
  AovItem a;
  a.depth = uintBitsToFloat(0x7f800000u);
  a.primid = RAIO_NO_HIT;
  a.normal = vec3(0.0f);
  a.albedo = vec3(0.0f);
  return a;
}

// The paper's F5 and F6 tests: raster-only fills, one colour per pixel from its x or y.
RAIO_FN vec3 fill_color(RAIO_IN(FrameParams) fp, uint local, bool by_x) {
  uint pixel = fp.tile_offset + local;
  uvec2 row_col = exact_divmod(pixel, fp.width);
  float x = float(row_col.y) / float(max(fp.width, 2u) - 1u);
  float y = float(row_col.x) / float(max(fp.height, 2u) - 1u);
  return by_x ? vec3(x, 1.0f - x, 0.5f) : vec3(0.5f, y, 1.0f - y);
}

// The paper's F7 test: the ray direction as a colour.
RAIO_FN vec3 direction_color(RAIO_IN(RayItem) ray) { return ray.dir * 0.5f + vec3(0.5f); }

RAIO_NAMESPACE_END
#endif
