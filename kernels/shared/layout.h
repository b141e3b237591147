// Buffer records shared by the host, the CPU backend and the GLSL kernels. Scalar block layout
// on the GPU (vec3 = 12 bytes, 4-byte aligned) matches GLM's vec3, so one definition serves
// both; the static_asserts below pin every size and the offsets that matter.
#ifndef RAIO_LAYOUT_H
#define RAIO_LAYOUT_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

RAIO_CONST uint RAIO_NO_HIT = 0xffffffffu;
RAIO_CONST uint RAIO_MAX_LIGHTS = 16u;

// Frame flags (FrameParams.flags).
RAIO_CONST uint RAIO_FLAG_MT_EPSILON = 1u;   // the paper's Moller-Trumbore with EPSILON
RAIO_CONST uint RAIO_FLAG_HAS_NORMALS = 2u;  // TriangleNormals buffer present
RAIO_CONST uint RAIO_FLAG_USE_BVH = 4u;      // traverse BvhNode[] instead of the flat list
RAIO_CONST uint RAIO_FLAG_WRITE_AOV = 8u;    // shade adds every sample's AovItem terms (docs/aov.md)
// Scene features (shared/shading_inputs.h, shared/sky.h). Each is a specialization constant
// on Vulkan and a hoisted branch on the CPU: a scene without it runs none of its code.
RAIO_CONST uint RAIO_FLAG_SHADING_INPUTS = 16u;  // textures or vertex colours: per-hit materials
RAIO_CONST uint RAIO_FLAG_EMISSIVE = 32u;        // some material emits (Material.emissive_*)
RAIO_CONST uint RAIO_FLAG_HIT_FILTER = 64u;      // some triangle is alpha-tested or culls its back
RAIO_CONST uint RAIO_FLAG_SKY = 128u;            // rays that miss see a colour or an environment
RAIO_CONST uint RAIO_FLAG_HAS_COLORS = 256u;     // TriangleColors buffer present
RAIO_CONST uint RAIO_FLAG_HAS_TANGENTS = 512u;   // TriangleTangents buffer present
// Samples spread over the pixel for every prefix (a render with a time limit may stop at any
// count): shared/rng.h's progressive_offset instead of strata of a grid sized for spp.
RAIO_CONST uint RAIO_FLAG_PROGRESSIVE = 65536u;

// Triangle.flags
RAIO_CONST uint RAIO_TRI_ALPHA_MASK = 1u;     // alpha below the material's cutoff lets rays through
RAIO_CONST uint RAIO_TRI_CULL_BACK = 2u;      // single-sided and open: camera/mirror rays skip its back
RAIO_CONST uint RAIO_TRI_VARYING = 4u;        // its material varies over it (textures, vertex colours)

// Camera.projection
RAIO_CONST uint RAIO_CAMERA_PERSPECTIVE = 0u;
RAIO_CONST uint RAIO_CAMERA_ORTHOGRAPHIC = 1u;

// Light.type, the KHR_lights_punctual kinds.
RAIO_CONST uint RAIO_LIGHT_POINT = 0u;
RAIO_CONST uint RAIO_LIGHT_SPOT = 1u;
RAIO_CONST uint RAIO_LIGHT_DIRECTIONAL = 2u;

// One path vertex in flight. A path keeps its slot's pixel for its whole life, so every
// write to the film for that pixel comes from one invocation per pass: no atomics, and the
// image is the same for any thread count or dispatch order.
struct RayItem {
  vec3 origin;
  float tmax;
  vec3 dir;
  uint pixel;       // index into the device's film (a pixel of the frame's region, row-major)
  vec3 throughput;  // product of mirror reflectances along the path
  uint depth;       // bounce number, 0 for camera rays (shading_inputs.h: pack_depth)
};

// Closest hit of RayItem with the same queue index. prim is the Triangle index in the
// traversal order (after any BVH reordering); RAIO_NO_HIT on a miss.
struct HitItem {
  float t;
  float u;  // barycentric weight of v1
  float v;  // barycentric weight of v2
  uint prim;
};

// A shadow ray with the radiance it carries if nothing blocks it. Slot = ray index * light
// count + light index; radiance of zero (or tmax <= 0) means "nothing to test".
struct ShadowItem {
  vec3 origin;
  float tmax;
  vec3 dir;
  uint pixel;
  vec3 radiance;
  uint pad;
};

// Positions only: the intersect and occlude passes read nothing else. id is the load-order
// index (stable across BVH reordering), used for the primid AOV and for TriangleNormals.
struct Triangle {
  vec3 v0;
  uint id;
  vec3 v1;
  uint material;
  vec3 v2;
  uint flags;  // RAIO_TRI_*
};

// Per-vertex shading normals, indexed by Triangle.id; uploaded only when the scene has them.
struct TriangleNormals {
  vec3 n0;
  vec3 n1;
  vec3 n2;
};

// The paper's Phong material in radiometric form (see phong.h) plus mirror reflectance.
struct Material {
  vec3 diffuse;  // albedo; the BRDF term is diffuse / pi
  float shininess;
  vec3 specular;  // energy-normalized Phong lobe weight
  float emissive_r;  // emitted radiance (glTF emissiveFactor x strength), seen by camera and
  vec3 ambient;      // mirror rays only: emissive surfaces light nothing (RAIO_FLAG_EMISSIVE)
  float emissive_g;
  vec3 mirror;  // perfect mirror reflectance, traced to FrameParams.max_depth
  float emissive_b;
};

// KHR_lights_punctual light, in that extension's units: intensity is candela for point and
// spot lights, lux for directional ones (colour already multiplied in).
struct Light {
  vec3 position;
  uint type;
  vec3 direction;  // direction the light travels (spot, directional), unit length
  float range;     // 0 = infinite
  vec3 intensity;
  float cos_inner;
  float cos_outer;
  float pad0;
  float pad1;
  float pad2;
};

// A pinhole or orthographic camera in the paper's form: the pixel (x, y) maps to the point
// p0 + du * x + dv * y on the image plane (y grows downwards).
// cone_width/cone_spread: the ray cone of a pixel (Akenine-Moller et al. 2019), for texture
// LOD: width at the camera (orthographic: the pixel's size; pinhole: 0) and spread angle.
struct Camera {
  vec3 eye;
  uint projection;
  vec3 p0;
  float cone_width;
  vec3 du;
  float cone_spread;
  vec3 dv;
  float pad2;
  vec3 forward;
  float pad3;
};

// Flattened BVH node shared by both traversals. Interior: child_or_first is the left child,
// the right child is the next node... see bvh_traverse.h for the exact convention.
struct BvhNode {
  vec3 bmin;
  uint child_or_first;
  vec3 bmax;
  uint count;  // 0 = interior node, else number of triangles in the leaf
};

// Per-pixel auxiliary outputs (docs/aov.md). On a device's film they are sums over the samples
// rendered, like the film's radiance: normal and albedo get one term per sample (Open Image
// Denoise's rules: through mirror-dominated surfaces, those of the first other surface the
// mirror ray meets or of the sky it escapes to), depth and z one per camera ray that hits (the
// film's w counts those: the coverage). In a RenderResult they are means: normal and albedo over
// the samples, depth and z over the samples that hit (+inf where none did), alpha the coverage.
struct AovItem {
  vec3 normal;  // shading normal facing the ray, 0 where the path escaped
  float depth;  // distance along the unit camera ray
  vec3 albedo;  // reflectance of the surface (diffuse + specular, clamped to 1) or the sky, 0..1
  float z;      // camera-space depth: depth times the ray's cosine to the view axis
  uint primid;  // sample 0's Triangle.id, RAIO_NO_HIT (-1 as int) on a miss: ids do not average
  float alpha;  // means only (0 on a device): the fraction of camera rays that hit
  uint pad0;
  uint pad1;
};

// Per-vertex texture coordinates of one triangle, indexed by Triangle.id: (TEXCOORD_0.xy,
// TEXCOORD_1.xy) per vertex. Uploaded only for scenes with RAIO_FLAG_SHADING_INPUTS.
struct TriangleUVs {
  vec4 uv0;
  vec4 uv1;
  vec4 uv2;
};

// COLOR_0 (RGBA, 1 where a primitive has none) per vertex, by Triangle.id.
struct TriangleColors {
  vec4 c0;
  vec4 c1;
  vec4 c2;
};

// World-space TANGENT (xyz, w = bitangent sign) per vertex, by Triangle.id; zero where a
// primitive has neither tangents nor a normal map.
struct TriangleTangents {
  vec4 t0;
  vec4 t1;
  vec4 t2;
};

RAIO_CONST uint RAIO_NO_TEXTURE = 0xffffffffu;

// The glTF inputs of a material that vary per hit (shared/shading_inputs.h), by material index.
// Factors are the file's; textures are TextureRef indices or RAIO_NO_TEXTURE.
struct ShadingMaterial {
  vec4 base_color;  // baseColorFactor (linear RGBA)
  vec3 emissive;    // emissiveFactor x KHR_materials_emissive_strength
  float alpha_cutoff;
  float metallic;
  float roughness;
  float normal_scale;
  float occlusion_strength;
  uint base_texture;
  uint metallic_roughness_texture;
  uint normal_texture;
  uint occlusion_texture;
  uint emissive_texture;
  uint fixed_fields;  // RAIO_FIXED_*: Phong fields extras.raio sets, kept as Material holds them
  uint pad0;
  uint pad1;
};
RAIO_CONST uint RAIO_FIXED_DIFFUSE = 1u;
RAIO_CONST uint RAIO_FIXED_SPECULAR = 2u;
RAIO_CONST uint RAIO_FIXED_SHININESS = 4u;
RAIO_CONST uint RAIO_FIXED_AMBIENT = 8u;
RAIO_CONST uint RAIO_FIXED_MIRROR = 16u;

// TextureRef.sampling bits.
RAIO_CONST uint RAIO_WRAP_REPEAT = 0u;
RAIO_CONST uint RAIO_WRAP_CLAMP = 1u;
RAIO_CONST uint RAIO_WRAP_MIRROR = 2u;
RAIO_CONST uint RAIO_SAMPLER_WRAP_T_SHIFT = 2u;
RAIO_CONST uint RAIO_SAMPLER_MAG_LINEAR = 16u;
RAIO_CONST uint RAIO_SAMPLER_MIN_LINEAR = 32u;
RAIO_CONST uint RAIO_SAMPLER_MIP_NEAREST = 64u;
RAIO_CONST uint RAIO_SAMPLER_MIP_LINEAR = 128u;
RAIO_CONST uint RAIO_SAMPLER_SRGB = 256u;    // RGB channels are sRGB-encoded (colour textures)
RAIO_CONST uint RAIO_SAMPLER_FLOAT3 = 512u;  // texels are 3 float words (environments), else RGBA8

// One use of an image: where its texels sit in the texel pool, how it is sampled and the
// KHR_texture_transform applied to its texture coordinates: uv' = (dot(row0, (u, v, 1)),
// dot(row1, (u, v, 1))).
struct TextureRef {
  vec3 row0;
  uint offset;  // pool index of level 0's first texel (words)
  vec3 row1;
  uint size;    // width | height << 16
  uint levels;  // mip levels stored (1: level 0 only)
  uint sampling;  // RAIO_WRAP_* (s) | RAIO_WRAP_* << 2 (t) | RAIO_SAMPLER_*
  uint texcoord;  // 0 or 1
  float lod_bias;  // 0.5 log2(width height |det of the transform|): the texture's part of the LOD
};

// What rays that leave the scene see: a colour, or an equirectangular environment (+Y up; the
// image's centre column looks down -Z) rotated about +Y and scaled. Kept after the lights in
// their uniform block.
struct SkyParams {
  vec3 background;
  uint environment;  // TextureRef index, RAIO_NO_TEXTURE for the plain colour
  float rotation_cos;
  float rotation_sin;
  float scale;
  uint pad0;
};

// Everything a pass needs besides buffers; fits a 128-byte push-constant block with PassParams.
// A tile is a rectangle of the image; the film a device accumulates into covers the frame's
// region (the whole image, or a crop of it), so a pixel has two indices: y * width + x in the
// image (the sample sequence's key) and its place in the film (RayItem.pixel). Tile fields left
// at zero mean the whole image as one tile into a film of the whole image (tests, benchmarks).
struct FrameParams {
  uint width;   // of the whole image: the camera's frame
  uint height;
  uint tile_x;  // the tile's top-left pixel in the image
  uint tile_y;
  uint tile_width;   // 0: the image width
  uint tile_pixels;  // tile_width * the tile's rows
  uint film_base;    // film index of the tile's top-left pixel
  uint film_stride;  // film entries per row (the region's width); 0: the tile width
  uint sample_index;
  uint spp;
  uint seed;
  uint max_depth;  // mirror bounces traced after the camera ray
  uint light_count;
  uint triangle_count;
  uint node_count;
  uint flags;
  vec3 ambient;  // ambient light of the paper's model, 0 by default
  float pad0;
};

RAIO_NAMESPACE_END

#ifdef __cplusplus
#include <cstddef>
namespace raio::gpu {
static_assert(sizeof(RayItem) == 48 && offsetof(RayItem, dir) == 16 && offsetof(RayItem, throughput) == 32);
static_assert(sizeof(HitItem) == 16);
static_assert(sizeof(ShadowItem) == 48 && offsetof(ShadowItem, radiance) == 32);
static_assert(sizeof(Triangle) == 48 && offsetof(Triangle, v1) == 16 && offsetof(Triangle, v2) == 32);
static_assert(sizeof(TriangleNormals) == 36);
static_assert(sizeof(Material) == 64 && offsetof(Material, mirror) == 48);
static_assert(sizeof(Light) == 64 && offsetof(Light, intensity) == 32);
static_assert(sizeof(Camera) == 80 && offsetof(Camera, forward) == 64);
static_assert(sizeof(BvhNode) == 32 && offsetof(BvhNode, bmax) == 16);
static_assert(sizeof(AovItem) == 48 && offsetof(AovItem, albedo) == 16 && offsetof(AovItem, primid) == 32);
static_assert(sizeof(FrameParams) == 80 && offsetof(FrameParams, ambient) == 64);
static_assert(sizeof(TriangleUVs) == 48 && sizeof(TriangleColors) == 48 && sizeof(TriangleTangents) == 48);
static_assert(sizeof(ShadingMaterial) == 80 && offsetof(ShadingMaterial, base_texture) == 48);
static_assert(sizeof(TextureRef) == 48 && offsetof(TextureRef, levels) == 32);
static_assert(sizeof(SkyParams) == 32);
}  // namespace raio::gpu
#endif

#endif
