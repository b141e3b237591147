// What shade knows about a hit point, and the per-hit evaluation of a glTF material whose
// inputs vary over a triangle (textures, vertex colours; RAIO_FLAG_SHADING_INPUTS): base
// colour x COLOR_0 x baseColorTexture, metallic/roughness x their texture, then the same
// metallic-roughness -> Phong mapping the loader applies to constant materials
// (docs/materials.md), occlusion on the ambient term, emissive texture, normal map.
// Texture LOD: ray cones (Akenine-Moller et al., "Texture Level of Detail Strategies for
// Real-Time Ray Tracing", Ray Tracing Gems 2019, ch. 20), the cone's width carried along
// mirror paths in RayItem.depth's high half.
#ifndef RAIO_SHADING_INPUTS_H
#define RAIO_SHADING_INPUTS_H
#include "layout.h"
#include "scene_access.h"
#include "texture_sample.h"

RAIO_NAMESPACE_BEGIN

struct SurfacePoint {
  vec3 p;
  vec3 ng;  // unit geometric normal, on the side the ray came from
  vec3 ns;  // unit shading normal, same hemisphere as ng
  uint material;
  uint id;
  Material mat;      // the material at this point (constant, or evaluated per hit)
  float cone_width;  // the ray cone's width at p (shading-input scenes only, else 0)
};

// RayItem.depth: the bounce in the low 15 bits; the high 16 are the top half of the float
// cone width at the ray's origin (truncated: exact on both backends, 2^-7 relative).
// Bit 15: the mirror ray still carries its pixel's AOV sample (stages.h, aov_passes_on);
// bounces stay below RAIO_MAX_DEPTH + 1 = 65.
RAIO_CONST uint RAIO_DEPTH_MASK = 0x7fffu;
RAIO_CONST uint RAIO_DEPTH_AOV_PENDING = 0x8000u;
RAIO_FN uint ray_bounce(RAIO_IN(RayItem) r) { return r.depth & RAIO_DEPTH_MASK; }
RAIO_FN float ray_cone_origin(RAIO_IN(RayItem) r) { return uintBitsToFloat(r.depth & 0xffff0000u); }
RAIO_FN uint pack_depth(uint bounce, float cone_width) {
  return (floatBitsToUint(cone_width) & 0xffff0000u) | (bounce & RAIO_DEPTH_MASK);
}

RAIO_FN vec3 material_emissive(RAIO_IN(Material) m) { return vec3(m.emissive_r, m.emissive_g, m.emissive_b); }

// The alpha an alpha-tested triangle has at barycentrics (u, v): baseColorFactor.a x COLOR_0.a
// x the base texture's alpha at level 0 (traversal has no ray cone; cut-out edges of distant
// surfaces are therefore as sharp as the texture).
RAIO_FN float triangle_alpha(RAIO_SCENE_PARAMS uint flags, RAIO_IN(Triangle) tri, float u, float v) {
  ShadingMaterial sm = RAIO_SHADING_MATERIAL(tri.material);
  float a = sm.base_color.w;
  float w = 1.0f - u - v;
  if ((flags & RAIO_FLAG_HAS_COLORS) != 0u) {
    TriangleColors tc = RAIO_COLORS(tri.id);
    a *= tc.c0.w * w + tc.c1.w * u + tc.c2.w * v;
  }
  if (sm.base_texture != RAIO_NO_TEXTURE) {
    TriangleUVs tu = RAIO_UVS(tri.id);
    vec4 uvs = tu.uv0 * w + tu.uv1 * u + tu.uv2 * v;
    a *= sample_texture(RAIO_SCENE_ARGS sm.base_texture, uvs, vec2(-100.0f)).w;
  }
  return a;
}

// Whether a ray's hit on tri at (u, v) counts (RAIO_FLAG_HIT_FILTER): a MASK cut-out lets
// every ray through where alpha < alphaCutoff; a single-sided open surface is skipped from
// behind by camera and mirror rays (closest-hit queries), while its back still casts shadows.
RAIO_FN bool hit_counts(RAIO_SCENE_PARAMS uint flags, RAIO_IN(Triangle) tri, vec3 dir, float u, float v,
                        bool closest) {
  if (closest && (tri.flags & RAIO_TRI_CULL_BACK) != 0u &&
      dot(cross(tri.v1 - tri.v0, tri.v2 - tri.v0), dir) > 0.0f)
    return false;
  if ((tri.flags & RAIO_TRI_ALPHA_MASK) != 0u)
    return triangle_alpha(RAIO_SCENE_ARGS flags, tri, u, v) >= RAIO_SHADING_MATERIAL(tri.material).alpha_cutoff;
  return true;
}

// Evaluates s.mat (and s.ns with a normal map) for a triangle whose material varies over it.
// cam gives the cone at the camera; the cone's width at the hit is kept for the mirror ray.
RAIO_FN void apply_shading_inputs(RAIO_SCENE_PARAMS uint flags, RAIO_IN(Camera) cam, RAIO_IN(RayItem) ray,
                                  RAIO_IN(HitItem) hit, RAIO_IN(Triangle) tri, RAIO_INOUT(SurfacePoint) s) {
  float w0 = (ray_bounce(ray) == 0u) ? cam.cone_width : ray_cone_origin(ray);
  s.cone_width = w0 + cam.cone_spread * hit.t;
  if ((tri.flags & RAIO_TRI_VARYING) == 0u) return;
  ShadingMaterial sm = RAIO_SHADING_MATERIAL(tri.material);
  float w = 1.0f - hit.u - hit.v;
  TriangleUVs tu = RAIO_UVS(tri.id);
  vec4 uvs = tu.uv0 * w + tu.uv1 * hit.u + tu.uv2 * hit.v;

  // Level of detail per texture-coordinate set: log2 of the cone's footprint on the surface
  // (width / |cos|) in texture-coordinate units, via the triangle's uv-to-world area ratio.
  vec3 e1 = tri.v1 - tri.v0;
  vec3 e2 = tri.v2 - tri.v0;
  vec3 c = cross(e1, e2);
  float world_area = sqrt(dot(c, c));
  float cos_view = abs(dot(ray.dir, c)) / max(world_area, 1.0e-30f);
  float footprint = lod_log2(s.cone_width / max(cos_view, 1.0e-4f));
  vec4 d1 = tu.uv1 - tu.uv0;
  vec4 d2 = tu.uv2 - tu.uv0;
  float area0 = abs(d1.x * d2.y - d1.y * d2.x);
  float area1 = abs(d1.z * d2.w - d1.w * d2.z);
  vec2 lods = vec2(0.5f * (lod_log2(area0) - lod_log2(world_area)) + footprint,
                   0.5f * (lod_log2(area1) - lod_log2(world_area)) + footprint);

  // The five textures in one loop (one inlined sample_texture: lavapipe inlines every call).
  // Slots: 0 base colour, 1 metallic-roughness, 2 occlusion, 3 emissive, 4 normal.
  vec4 texel[5];
  for (uint k = 0u; k < 5u; ++k) {
    uint ref = (k == 0u) ? sm.base_texture
               : (k == 1u) ? sm.metallic_roughness_texture
               : (k == 2u) ? sm.occlusion_texture
               : (k == 3u) ? sm.emissive_texture
                           : sm.normal_texture;
    texel[k] = vec4(1.0f);
    if (ref != RAIO_NO_TEXTURE) texel[k] = sample_texture(RAIO_SCENE_ARGS ref, uvs, lods);
  }
  vec4 base = sm.base_color;
  if ((flags & RAIO_FLAG_HAS_COLORS) != 0u) {
    TriangleColors tc = RAIO_COLORS(tri.id);
    base *= tc.c0 * w + tc.c1 * hit.u + tc.c2 * hit.v;
  }
  if (sm.base_texture != RAIO_NO_TEXTURE) base *= texel[0];
  float metal = sm.metallic;
  float rough = sm.roughness;
  if (sm.metallic_roughness_texture != RAIO_NO_TEXTURE) {
    rough *= texel[1].y;
    metal *= texel[1].z;
  }
  float occlusion = 1.0f;
  if (sm.occlusion_texture != RAIO_NO_TEXTURE) occlusion = 1.0f + sm.occlusion_strength * (texel[2].x - 1.0f);

  vec3 rgb = vec3(base.x, base.y, base.z);
  vec3 diffuse = rgb * (1.0f - metal);
  uint fixed_fields = sm.fixed_fields;
  if ((fixed_fields & RAIO_FIXED_DIFFUSE) == 0u) s.mat.diffuse = diffuse;
  if ((fixed_fields & RAIO_FIXED_SPECULAR) == 0u) s.mat.specular = vec3(0.04f) * (1.0f - metal) + rgb * metal;
  if ((fixed_fields & RAIO_FIXED_SHININESS) == 0u) {
    float alpha = rough * rough;
    float a2 = alpha * alpha;
    s.mat.shininess = (a2 > 0.0f) ? clamp(2.0f / a2 - 2.0f, 1.0f, 10000.0f) : 10000.0f;
  }
  if ((fixed_fields & RAIO_FIXED_MIRROR) == 0u) s.mat.mirror = (rough <= 0.05f) ? rgb * metal : vec3(0.0f);
  // As the loader's mapping: diffuse plus the glossy lobe's weight unless the point mirrors.
  if ((fixed_fields & RAIO_FIXED_AMBIENT) == 0u) {
    bool mirrors = s.mat.mirror.x > 0.0f || s.mat.mirror.y > 0.0f || s.mat.mirror.z > 0.0f;
    s.mat.ambient = (mirrors ? diffuse : diffuse + s.mat.specular) * occlusion;
  }
  if (sm.emissive_texture != RAIO_NO_TEXTURE) {
    vec4 e = texel[3];
    s.mat.emissive_r = sm.emissive.x * e.x;
    s.mat.emissive_g = sm.emissive.y * e.y;
    s.mat.emissive_b = sm.emissive.z * e.z;
  }

  // Normal map in the tangent frame (T, B = sign x N x T, N), reversed on a back face as glTF
  // asks; a perturbed normal that leaves the visible hemisphere is not used.
  if (sm.normal_texture != RAIO_NO_TEXTURE && (flags & RAIO_FLAG_HAS_TANGENTS) != 0u) {
    TriangleTangents tt = RAIO_TANGENTS(tri.id);
    vec4 t4 = tt.t0 * w + tt.t1 * hit.u + tt.t2 * hit.v;
    float side = (dot(c, ray.dir) > 0.0f) ? -1.0f : 1.0f;
    vec3 n = s.ns;
    vec3 t = vec3(t4.x, t4.y, t4.z) * side;
    t = t - n * dot(n, t);
    float tl = dot(t, t);
    if (tl > 1.0e-20f) {
      t = t * (1.0f / sqrt(tl));
      vec3 b = cross(n, t) * (((t4.w < 0.0f) ? -1.0f : 1.0f) * side);
      vec4 tn = texel[4];
      float nx = (tn.x * 2.0f - 1.0f) * sm.normal_scale;
      float ny = (tn.y * 2.0f - 1.0f) * sm.normal_scale;
      float nz = tn.z * 2.0f - 1.0f;
      vec3 m = t * nx + b * ny + n * nz;
      float ml = dot(m, m);
      if (ml > 0.0f) {
        m = m * (1.0f / sqrt(ml));
        if (dot(m, s.ng) > 0.0f) s.ns = m;
      }
    }
  }
}

RAIO_NAMESPACE_END
#endif
