// Every Vulkan kernel's declarations: buffers at the binding numbers of shared/bindings.h,
// push constants, specialization constants and the scene-access macros the shared headers
// expect. A kernel includes this, then shared/stages.h, and reads `fp` (FrameParams with its
// flags replaced by the specialized ones) rather than the push block directly.
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require

#include "shared/layout.h"
#include "shared/bindings.h"

// The CPU side computes these with GLM's formulas (-ffp-contract=off); GLSL's built-ins may
// use approximate reciprocal square roots or fused forms. The same formulas here, plus the
// host's NoContraction pass (engine/vulkan/spirv_exact.h), make both backends round alike,
// which decides ties such as coplanar triangles and rays through shared edges.
vec3 raio_cross(vec3 x, vec3 y) {
  return vec3(x.y * y.z - y.y * x.z, x.z * y.x - y.z * x.x, x.x * y.y - y.x * x.y);
}
#define cross(a, b) raio_cross(a, b)
// GLM's reflect, operation for operation: the built-in is an extended instruction that
// NoContraction cannot mark, and lavapipe lowers it to a fused multiply-add.
vec3 raio_reflect(vec3 i, vec3 n) { return i - n * dot(n, i) * 2.0; }
#define reflect(i, n) raio_reflect(i, n)
#define inversesqrt(x) (1.0 / sqrt(x))
#define normalize(v) ((v) * (1.0 / sqrt(dot((v), (v)))))

// A bookkeeping kernel defines RAIO_LOCAL_SIZE_SET and declares its own size.
#ifndef RAIO_LOCAL_SIZE_SET
layout(local_size_x = RAIO_WORKGROUP_SIZE) in;
#endif

layout(constant_id = RAIO_SPEC_FLAGS) const uint SPEC_FLAGS = 0u;
layout(constant_id = RAIO_SPEC_LIGHT_COUNT) const uint SPEC_LIGHT_COUNT = 0u;
layout(constant_id = RAIO_SPEC_HAS_OUTPUT_QUEUE) const bool SPEC_HAS_OUTPUT_QUEUE = false;
// The device profile (engine/vulkan/device_profile.h): reads through texel views or storage
// buffers, and how many workgroup ranges a dispatch is dealt into.
layout(constant_id = RAIO_SPEC_TEXEL_READS) const bool SPEC_TEXEL_READS = true;
layout(constant_id = RAIO_SPEC_DISPATCH_RANGES) const uint SPEC_DISPATCH_RANGES = 1u;

// Scene data, as 16-byte words: storage buffers, and the same buffers as texel views.
layout(set = 0, binding = RAIO_BIND_TRIANGLES) readonly buffer TriangleWords { uvec4 triangle_words[]; };
layout(set = 0, binding = RAIO_BIND_NODES) readonly buffer NodeWords { uvec4 node_words[]; };
layout(set = 0, binding = RAIO_BIND_MATERIALS) readonly buffer MaterialWords { uvec4 material_words[]; };
layout(set = 0, binding = RAIO_BIND_TRIANGLES_TEXELS) uniform usamplerBuffer triangle_texels;
layout(set = 0, binding = RAIO_BIND_NODES_TEXELS) uniform usamplerBuffer node_texels;
layout(set = 0, binding = RAIO_BIND_MATERIALS_TEXELS) uniform usamplerBuffer material_texels;
layout(scalar, set = 0, binding = RAIO_BIND_NORMALS) readonly buffer Norms { TriangleNormals normals[]; };
layout(scalar, set = 0, binding = RAIO_BIND_LIGHTS) uniform Lights { Light lights[RAIO_MAX_LIGHTS]; SkyParams sky; };
// Shading-input scenes (textures, vertex colours): see shared/bindings.h.
layout(set = 0, binding = RAIO_BIND_TEXEL_POOL) uniform usamplerBuffer pool_words;
layout(set = 0, binding = RAIO_BIND_SHADING_MATERIALS) uniform usamplerBuffer shading_material_texels;
layout(set = 0, binding = RAIO_BIND_TEXTURE_REFS) uniform usamplerBuffer texture_ref_texels;
layout(set = 0, binding = RAIO_BIND_UVS) uniform usamplerBuffer uv_texels;
layout(set = 0, binding = RAIO_BIND_COLORS) uniform usamplerBuffer color_texels;
layout(set = 0, binding = RAIO_BIND_TANGENTS) uniform usamplerBuffer tangent_texels;
layout(scalar, set = 0, binding = RAIO_BIND_CAMERA) uniform CameraBlock { Camera camera; };

// Wavefront buffers: written through storage bindings as whole 16-byte words (a device that
// runs a store as a loop over its SIMD lanes does one loop per word instead of one per
// member), read by later passes through the texel views or the same storage bindings.
layout(set = 0, binding = RAIO_BIND_FILM) buffer Film { vec4 film[]; };
layout(set = 0, binding = RAIO_BIND_AOV) buffer Aov { uvec4 aov_words[]; };
layout(set = 0, binding = RAIO_BIND_RAYS_IN) buffer RaysIn { uvec4 rays_in_words[]; };
layout(set = 0, binding = RAIO_BIND_RAYS_OUT) writeonly buffer RaysOut { uvec4 rays_out_words[]; };
layout(set = 0, binding = RAIO_BIND_HITS) buffer Hits { uvec4 hit_words[]; };
layout(set = 0, binding = RAIO_BIND_SHADOWS) buffer Shadows { uvec4 shadow_words[]; };
layout(set = 0, binding = RAIO_BIND_COUNTERS) buffer Counters { uint counters[]; };
layout(scalar, set = 0, binding = RAIO_BIND_DISPATCH) buffer Dispatch { uvec3 dispatch_args[]; };
layout(set = 0, binding = RAIO_BIND_FILM_TEXELS) uniform usamplerBuffer film_texels;
layout(set = 0, binding = RAIO_BIND_RAYS_IN_TEXELS) uniform usamplerBuffer ray_texels;
layout(set = 0, binding = RAIO_BIND_HITS_TEXELS) uniform usamplerBuffer hit_texels;
layout(set = 0, binding = RAIO_BIND_SHADOWS_TEXELS) uniform usamplerBuffer shadow_texels;

// One 16-byte word of a buffer a pass reads, by the profile's path. The condition is a
// specialization constant: the other path is compiled away.
#define RAIO_WORD_READER(fn, texels, words)       \
  uvec4 fn(uint i) {                              \
    if (SPEC_TEXEL_READS) return texelFetch(texels, int(i)); \
    return words[i];                              \
  }
RAIO_WORD_READER(triangle_word, triangle_texels, triangle_words)
RAIO_WORD_READER(node_word, node_texels, node_words)
RAIO_WORD_READER(material_word, material_texels, material_words)
RAIO_WORD_READER(ray_word, ray_texels, rays_in_words)
RAIO_WORD_READER(hit_word, hit_texels, hit_words)
RAIO_WORD_READER(shadow_word, shadow_texels, shadow_words)
uvec4 film_word(uint i) {
  if (SPEC_TEXEL_READS) return texelFetch(film_texels, int(i));
  return floatBitsToUint(film[i]);
}

layout(scalar, push_constant) uniform Push {
  FrameParams push_fp;
  PassParams pass;
};

// Copies of the uniform data the kernels read, taken first thing in main() (load_uniforms):
// lavapipe loads a uniform once for all lanes only outside all control flow; after any `if`,
// an early return included, every load is a gather of one scalar load per lane and component
// (a Camera is ~300 instructions that way, most of raygen).
Camera u_camera;
PassParams u_pass;
Light u_lights[RAIO_MAX_LIGHTS];
SkyParams u_sky;
void load_uniforms() {
  u_camera = camera;
  u_pass = pass;
  for (uint l = 0u; l < SPEC_LIGHT_COUNT; ++l) u_lights[l] = lights[l];
  if ((SPEC_FLAGS & RAIO_FLAG_SKY) != 0u) u_sky = sky;
}

// Three 16-byte words as vec3 + 32-bit field pairs: the shape of RayItem, ShadowItem and
// Triangle (layout.h pins their offsets).
#define RAIO_WORD_XYZ(w) uintBitsToFloat((w).xyz)
// The shading-input buffers have texel views only, on every profile.
#define RAIO_FETCH(tex, i) texelFetch(tex, int(i))

Triangle raio_triangle(uint i) {
  uvec4 a = triangle_word(3u * i);
  uvec4 b = triangle_word(3u * i + 1u);
  uvec4 c = triangle_word(3u * i + 2u);
  Triangle t;
  t.v0 = RAIO_WORD_XYZ(a);
  t.id = a.w;
  t.v1 = RAIO_WORD_XYZ(b);
  t.material = b.w;
  t.v2 = RAIO_WORD_XYZ(c);
  t.flags = c.w;
  return t;
}

BvhNode raio_node(uint i) {
  uvec4 a = node_word(2u * i);
  uvec4 b = node_word(2u * i + 1u);
  BvhNode n;
  n.bmin = RAIO_WORD_XYZ(a);
  n.child_or_first = a.w;
  n.bmax = RAIO_WORD_XYZ(b);
  n.count = b.w;
  return n;
}

Material raio_material(uint i) {
  vec4 a = uintBitsToFloat(material_word(4u * i));
  vec4 b = uintBitsToFloat(material_word(4u * i + 1u));
  vec4 c = uintBitsToFloat(material_word(4u * i + 2u));
  vec4 d = uintBitsToFloat(material_word(4u * i + 3u));
  Material m;
  m.diffuse = a.xyz;
  m.shininess = a.w;
  m.specular = b.xyz;
  m.emissive_r = b.w;
  m.ambient = c.xyz;
  m.emissive_g = c.w;
  m.mirror = d.xyz;
  m.emissive_b = d.w;
  return m;
}

ShadingMaterial raio_shading_material(uint i) {
  uvec4 a = RAIO_FETCH(shading_material_texels, 5u * i);
  uvec4 b = RAIO_FETCH(shading_material_texels, 5u * i + 1u);
  uvec4 c = RAIO_FETCH(shading_material_texels, 5u * i + 2u);
  uvec4 d = RAIO_FETCH(shading_material_texels, 5u * i + 3u);
  uvec4 e = RAIO_FETCH(shading_material_texels, 5u * i + 4u);
  ShadingMaterial m;
  m.base_color = uintBitsToFloat(a);
  m.emissive = RAIO_WORD_XYZ(b);
  m.alpha_cutoff = uintBitsToFloat(b.w);
  m.metallic = uintBitsToFloat(c.x);
  m.roughness = uintBitsToFloat(c.y);
  m.normal_scale = uintBitsToFloat(c.z);
  m.occlusion_strength = uintBitsToFloat(c.w);
  m.base_texture = d.x;
  m.metallic_roughness_texture = d.y;
  m.normal_texture = d.z;
  m.occlusion_texture = d.w;
  m.emissive_texture = e.x;
  m.fixed_fields = e.y;
  m.pad0 = e.z;
  m.pad1 = e.w;
  return m;
}

TextureRef raio_texture_ref(uint i) {
  uvec4 a = RAIO_FETCH(texture_ref_texels, 3u * i);
  uvec4 b = RAIO_FETCH(texture_ref_texels, 3u * i + 1u);
  uvec4 c = RAIO_FETCH(texture_ref_texels, 3u * i + 2u);
  TextureRef t;
  t.row0 = RAIO_WORD_XYZ(a);
  t.offset = a.w;
  t.row1 = RAIO_WORD_XYZ(b);
  t.size = b.w;
  t.levels = c.x;
  t.sampling = c.y;
  t.texcoord = c.z;
  t.lod_bias = uintBitsToFloat(c.w);
  return t;
}

// The per-vertex attributes (TriangleUVs, TriangleColors, TriangleTangents) are three float4
// texels each, one per corner.
#define RAIO_CORNER_ACCESSOR(T, name, texels, f0, f1, f2)     \
  T name(uint i) {                                            \
    T v;                                                      \
    v.f0 = uintBitsToFloat(RAIO_FETCH(texels, 3u * i));       \
    v.f1 = uintBitsToFloat(RAIO_FETCH(texels, 3u * i + 1u));  \
    v.f2 = uintBitsToFloat(RAIO_FETCH(texels, 3u * i + 2u));  \
    return v;                                                 \
  }
RAIO_CORNER_ACCESSOR(TriangleUVs, raio_uvs, uv_texels, uv0, uv1, uv2)
RAIO_CORNER_ACCESSOR(TriangleColors, raio_colors, color_texels, c0, c1, c2)
RAIO_CORNER_ACCESSOR(TriangleTangents, raio_tangents, tangent_texels, t0, t1, t2)

#define RAIO_SCENE_PARAMS
#define RAIO_SCENE_ARGS
#define RAIO_TRIANGLE(i) raio_triangle(i)
#define RAIO_NODE(i) raio_node(i)
#define RAIO_NORMALS(i) normals[i]
#define RAIO_MATERIAL(i) raio_material(i)
#define RAIO_LIGHT(i) u_lights[i]
#define RAIO_POOL_WORD(i) RAIO_FETCH(pool_words, i).x
#define RAIO_SHADING_MATERIAL(i) raio_shading_material(i)
#define RAIO_TEXTURE_REF(i) raio_texture_ref(i)
#define RAIO_UVS(i) raio_uvs(i)
#define RAIO_COLORS(i) raio_colors(i)
#define RAIO_TANGENTS(i) raio_tangents(i)
#define RAIO_SKY u_sky

RayItem ray_in(uint i) {
  uvec4 a = ray_word(3u * i);
  uvec4 b = ray_word(3u * i + 1u);
  uvec4 c = ray_word(3u * i + 2u);
  RayItem r;
  r.origin = RAIO_WORD_XYZ(a);
  r.tmax = uintBitsToFloat(a.w);
  r.dir = RAIO_WORD_XYZ(b);
  r.pixel = b.w;
  r.throughput = RAIO_WORD_XYZ(c);
  r.depth = c.w;
  return r;
}

// Only the field occlude needs.
uint ray_in_pixel(uint i) { return ray_word(3u * i + 1u).w; }

HitItem hit_in(uint i) {
  uvec4 a = hit_word(i);
  HitItem h;
  h.t = uintBitsToFloat(a.x);
  h.u = uintBitsToFloat(a.y);
  h.v = uintBitsToFloat(a.z);
  h.prim = a.w;
  return h;
}

ShadowItem shadow_in(uint i) {
  uvec4 a = shadow_word(3u * i);
  uvec4 b = shadow_word(3u * i + 1u);
  uvec4 c = shadow_word(3u * i + 2u);
  ShadowItem s;
  s.origin = RAIO_WORD_XYZ(a);
  s.tmax = uintBitsToFloat(a.w);
  s.dir = RAIO_WORD_XYZ(b);
  s.pixel = b.w;
  s.radiance = RAIO_WORD_XYZ(c);
  s.pad = c.w;
  return s;
}

vec4 film_in(uint i) { return uintBitsToFloat(film_word(i)); }

uvec4 word_of(vec3 v, float w) { return uvec4(floatBitsToUint(v), floatBitsToUint(w)); }
uvec4 word_of(vec3 v, uint w) { return uvec4(floatBitsToUint(v), w); }

#define RAIO_STORE_RAY(words, i, r)                    \
  do {                                                 \
    words[3u * (i)] = word_of((r).origin, (r).tmax);   \
    words[3u * (i) + 1u] = word_of((r).dir, (r).pixel); \
    words[3u * (i) + 2u] = word_of((r).throughput, (r).depth); \
  } while (false)

void store_ray_in(uint i, RayItem r) { RAIO_STORE_RAY(rays_in_words, i, r); }

// A camera ray without its third word (throughput, depth): on lavapipe a 16-byte store is a
// loop over the lanes, a third of raygen. Readers of bounce 0 take ray_in_camera's values,
// which are shared/stages.h raygen_item's: throughput vec3(1.0), depth 0.
void store_camera_ray(uint i, RayItem r) {
  rays_in_words[3u * i] = word_of(r.origin, r.tmax);
  rays_in_words[3u * i + 1u] = word_of(r.dir, r.pixel);
}

// ray_in for a queue that may be bounce 0's (camera rays, see store_camera_ray).
RayItem ray_in_bounce(uint i, uint bounce) {
  uvec4 a = ray_word(3u * i);
  uvec4 b = ray_word(3u * i + 1u);
  RayItem r;
  r.origin = RAIO_WORD_XYZ(a);
  r.tmax = uintBitsToFloat(a.w);
  r.dir = RAIO_WORD_XYZ(b);
  r.pixel = b.w;
  r.throughput = vec3(1.0);
  r.depth = 0u;
  if (bounce != 0u) {
    uvec4 c = ray_word(3u * i + 2u);
    r.throughput = RAIO_WORD_XYZ(c);
    r.depth = c.w;
  }
  return r;
}
void store_ray_out(uint i, RayItem r) { RAIO_STORE_RAY(rays_out_words, i, r); }

void store_hit(uint i, HitItem h) { hit_words[i] = uvec4(floatBitsToUint(vec3(h.t, h.u, h.v)), h.prim); }

void store_shadow(uint i, ShadowItem s) {
  shadow_words[3u * i] = word_of(s.origin, s.tmax);
  shadow_words[3u * i + 1u] = word_of(s.dir, s.pixel);
  shadow_words[3u * i + 2u] = word_of(s.radiance, s.pad);
}

// AovItem's three words (layout.h pins its offsets); shade reads and writes a pixel's sums.
AovItem load_aov(uint i) {
  uvec4 a = aov_words[3u * i];
  uvec4 b = aov_words[3u * i + 1u];
  uvec4 c = aov_words[3u * i + 2u];
  AovItem v;
  v.normal = RAIO_WORD_XYZ(a);
  v.depth = uintBitsToFloat(a.w);
  v.albedo = RAIO_WORD_XYZ(b);
  v.z = uintBitsToFloat(b.w);
  v.primid = c.x;
  v.alpha = uintBitsToFloat(c.y);
  v.pad0 = c.z;
  v.pad1 = c.w;
  return v;
}

void store_aov(uint i, AovItem v) {
  aov_words[3u * i] = word_of(v.normal, v.depth);
  aov_words[3u * i + 1u] = word_of(v.albedo, v.z);
  aov_words[3u * i + 2u] = uvec4(v.primid, floatBitsToUint(v.alpha), v.pad0, v.pad1);
}

// The frame parameters with flags and light count made compile-time constants; the host
// builds one pipeline per distinct value, so this equals push_fp.
FrameParams frame_params() {
  FrameParams f = push_fp;
  f.flags = SPEC_FLAGS;
  f.light_count = SPEC_LIGHT_COUNT;
  return f;
}

// Live items of the queue this pass consumes: every tile pixel for camera rays, else the
// device counter that the previous bounce's shade appended to.
uint queue_count(FrameParams f) {
  return u_pass.bounce == 0u ? f.tile_pixels : counters[RAIO_COUNTER_QUEUE + u_pass.bounce];
}
