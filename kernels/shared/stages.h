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
#include "shading_inputs.h"
#include "sky.h"
#include "traverse.h"

RAIO_NAMESPACE_BEGIN

// Tile-local index -> (x, y) in the image and the pixel's film index. Tiles are filled row by
// row; a zero tile_width means whole image rows, a zero film_stride a film as wide as the tile.
RAIO_FN uvec3 tile_pixel(RAIO_IN(FrameParams) fp, uint local) {
  uint tw = (fp.tile_width != 0u) ? fp.tile_width : fp.width;
  uint stride = (fp.film_stride != 0u) ? fp.film_stride : tw;
  uvec2 row_col = exact_divmod(local, tw);
  return uvec3(fp.tile_x + row_col.y, fp.tile_y + row_col.x, fp.film_base + row_col.x * stride + row_col.y);
}

// The current sample's sub-pixel position in image pixel (x, y). The sample sequence is keyed
// by the pixel's place in the image, never by the tile or film it lands in, so any tiling,
// region or device gives the same rays. The CPU's lane form of raygen calls this too.
RAIO_FN vec2 pixel_sample_offset(RAIO_IN(FrameParams) fp, uint x, uint y) {
  uint pixel = y * fp.width + x;
  if ((fp.flags & RAIO_FLAG_PROGRESSIVE) != 0u) return progressive_offset(pixel, fp.sample_index, fp.seed);
  uint state = rng_seed(pixel, fp.sample_index, fp.seed);
  return sample_offset(fp.sample_index, fp.spp, state);
}

// raygen: camera ray for tile-local index `local` of the current sample.
RAIO_FN RayItem raygen_item(RAIO_IN(FrameParams) fp, RAIO_IN(Camera) cam, uint local) {
  uvec3 p = tile_pixel(fp, local);
  vec2 px = vec2(float(p.x), float(p.y)) + pixel_sample_offset(fp, p.x, p.y);
  RayItem r;
  camera_ray(cam, px, r.origin, r.dir);
  r.tmax = RAIO_FAR;
  r.pixel = p.z;
  r.throughput = vec3(1.0f);
  r.depth = 0u;
  return r;
}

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
  s.mat = RAIO_MATERIAL(tri.material);
  s.cone_width = 0.0f;
  return s;
}

// surface_at plus, in scenes whose materials vary per hit, their evaluation at the hit.
RAIO_FN SurfacePoint shading_point(RAIO_SCENE_PARAMS RAIO_IN(FrameParams) fp, RAIO_IN(Camera) cam,
                                   RAIO_IN(RayItem) ray, RAIO_IN(HitItem) hit) {
  SurfacePoint s = surface_at(RAIO_SCENE_ARGS fp, ray, hit);
  if ((fp.flags & RAIO_FLAG_SHADING_INPUTS) != 0u)
    apply_shading_inputs(RAIO_SCENE_ARGS fp.flags, cam, ray, hit, RAIO_TRIANGLE(hit.prim), s);
  return s;
}

// Radiance a surface sends towards the viewer without any light: the paper's ambient term,
// plus what it emits (emissive surfaces light nothing else: they are not lights).
RAIO_FN vec3 shade_ambient(RAIO_SCENE_PARAMS RAIO_IN(FrameParams) fp, RAIO_IN(RayItem) ray,
                           RAIO_IN(SurfacePoint) s) {
  RAIO_SCENE_UNUSED
  if ((fp.flags & RAIO_FLAG_EMISSIVE) != 0u)
    return ray.throughput * (s.mat.ambient * fp.ambient + material_emissive(s.mat));
  return ray.throughput * s.mat.ambient * fp.ambient;
}

// What a hit adds to the film's w: 1 for a camera ray, so w sums the camera rays that hit (the
// coverage behind --alpha and the depth AOVs' means; alpha-tested holes are misses).
RAIO_FN float film_coverage(RAIO_IN(RayItem) ray) { return ray_bounce(ray) == 0u ? 1.0f : 0.0f; }

// Radiance a ray that hit nothing brings back (RAIO_FLAG_SKY).
RAIO_FN vec3 shade_miss(RAIO_SCENE_PARAMS RAIO_IN(Camera) cam, RAIO_IN(RayItem) ray) {
  return ray.throughput * sky_radiance(RAIO_SCENE_ARGS cam, ray.dir);
}

// The shadow ray towards light li, carrying the radiance it adds if unblocked. A light
// below the surface gives an empty item (radiance 0, tmax 0) that occlude skips.
RAIO_FN ShadowItem shadow_item(RAIO_SCENE_PARAMS RAIO_IN(RayItem) ray, RAIO_IN(SurfacePoint) s,
                               uint li) {
  ShadowItem sh;
  sh.pixel = ray.pixel;
  sh.pad = 0u;
  // One formula for all three backends (shading.h). The merge's GLSL copy of it, spelled out
  // as early returns, was a workaround for validation hazards whose cause was the Vulkan
  // backend's stand-in buffers (engine/vulkan/vulkan_backend.cpp, make_pass_sets), not this call.
  shadow_ray(RAIO_LIGHT(li), s.p, s.ng, s.ns, ray.dir, ray.throughput, s.mat.diffuse, s.mat.specular,
             s.mat.shininess, sh.origin, sh.dir, sh.tmax, sh.radiance);
  return sh;
}

// The mirror ray leaving s, if the material reflects and depth allows. Returns false when
// the path ends here.
RAIO_FN bool reflection_item(RAIO_SCENE_PARAMS RAIO_IN(FrameParams) fp, RAIO_IN(RayItem) ray,
                             RAIO_IN(SurfacePoint) s, RAIO_OUT(RayItem) next) {
  RAIO_SCENE_UNUSED
  vec3 m = s.mat.mirror;
  next = ray;
  if (ray_bounce(ray) >= fp.max_depth || (m.x <= 0.0f && m.y <= 0.0f && m.z <= 0.0f)) return false;
  vec3 d = reflect(ray.dir, s.ns);
  // An interpolated normal can send the mirror ray into the surface; fall back to ng.
  if (dot(d, s.ng) <= 0.0f) d = reflect(ray.dir, s.ng);
  next.origin = offset_ray_origin(s.p, s.ng);
  next.dir = normalize(d);
  next.tmax = RAIO_FAR;
  next.throughput = ray.throughput * m;
  // The cone's width at the mirror travels with the ray (0 outside shading-input scenes).
  next.depth = pack_depth(ray_bounce(ray) + 1u, s.cone_width);
  return true;
}

// AOVs (docs/aov.md): every sample adds its terms to the pixel's AovItem sums, one record per
// pixel per pass (a path keeps its pixel), so no atomics and the same sums on every device.

// Does the AOV sample pass through this surface to what its mirror ray meets (Open Image
// Denoise: the albedo and normal of a perfect mirror are those of what it shows)? When the
// mirror reflectance outweighs the diffuse one: the glossy lobe of a mirror material is its
// highlight (the glTF mapping gives a polished metal specular = mirror, diffuse 0).
RAIO_FN bool aov_passes_on(RAIO_IN(Material) m) {
  return m.mirror.x + m.mirror.y + m.mirror.z > m.diffuse.x + m.diffuse.y + m.diffuse.z;
}

// A surface's albedo for a denoiser: its whole reflectance, the diffuse part plus the glossy
// lobe's weight (a metal's specular colour, OIDN's rule for metals), at most 1 per channel.
RAIO_FN vec3 aov_albedo(RAIO_IN(Material) m) { return min(m.diffuse + m.specular, vec3(1.0f)); }

// Does this ray carry its pixel's AOV sample: camera rays, and mirror rays sent on by
// aov_passes_on.
RAIO_FN bool aov_pending(RAIO_IN(RayItem) ray) {
  return ray_bounce(ray) == 0u || (ray.depth & RAIO_DEPTH_AOV_PENDING) != 0u;
}

// A camera ray's hit: distance, camera z, and sample 0's id.
RAIO_FN void aov_add_camera_hit(RAIO_INOUT(AovItem) a, RAIO_IN(FrameParams) fp, RAIO_IN(Camera) cam,
                                RAIO_IN(RayItem) ray, RAIO_IN(HitItem) hit, uint id) {
  a.depth = a.depth + hit.t;
  a.z = a.z + hit.t * dot(ray.dir, cam.forward);
  if (fp.sample_index == 0u) a.primid = id;
}

// Albedo (scaled by the mirrors it came through) and normal of the surface a pending ray hit.
RAIO_FN void aov_add_surface(RAIO_INOUT(AovItem) a, RAIO_IN(RayItem) ray, RAIO_IN(SurfacePoint) s) {
  a.normal = a.normal + s.ns;
  a.albedo = a.albedo + ray.throughput * aov_albedo(s.mat);
}

// A pending ray that left the scene: the sky's colour (clamped to 1) as albedo, no normal.
RAIO_FN void aov_add_escape(RAIO_SCENE_PARAMS RAIO_INOUT(AovItem) a, RAIO_IN(FrameParams) fp, RAIO_IN(Camera) cam,
                            RAIO_IN(RayItem) ray) {
  if ((fp.flags & RAIO_FLAG_SKY) != 0u)
    a.albedo = a.albedo + ray.throughput * clamp(sky_radiance(RAIO_SCENE_ARGS cam, ray.dir), vec3(0.0f), vec3(1.0f));
  if (ray_bounce(ray) == 0u && fp.sample_index == 0u) a.primid = RAIO_NO_HIT;
}

// The hit's AOV terms. `next_pending`: the mirror ray this hit sent (reflected) carries the
// sample on instead of this surface taking it; set its RAIO_DEPTH_AOV_PENDING bit.
RAIO_FN bool aov_add_hit(RAIO_INOUT(AovItem) a, RAIO_IN(FrameParams) fp, RAIO_IN(Camera) cam, RAIO_IN(RayItem) ray,
                         RAIO_IN(HitItem) hit, RAIO_IN(SurfacePoint) s, bool reflected) {
  if (ray_bounce(ray) == 0u) aov_add_camera_hit(a, fp, cam, ray, hit, s.id);
  bool next_pending = false;
  if (aov_pending(ray)) {
    next_pending = reflected && aov_passes_on(s.mat);
    if (!next_pending) aov_add_surface(a, ray, s);
  }
  return next_pending;
}

// The paper's F5 and F6 tests: raster-only fills, one colour per pixel from its x or y.
RAIO_FN vec3 fill_color(RAIO_IN(FrameParams) fp, uint x, uint y, bool by_x) {
  float fx = float(x) / float(max(fp.width, 2u) - 1u);
  float fy = float(y) / float(max(fp.height, 2u) - 1u);
  return by_x ? vec3(fx, 1.0f - fx, 0.5f) : vec3(0.5f, fy, 1.0f - fy);
}

// The paper's F7 test: the ray direction as a colour.
RAIO_FN vec3 direction_color(RAIO_IN(RayItem) ray) { return ray.dir * 0.5f + vec3(0.5f); }

RAIO_NAMESPACE_END
#endif
