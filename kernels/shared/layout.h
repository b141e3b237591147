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
RAIO_CONST uint RAIO_FLAG_WRITE_AOV = 8u;    // shade writes AovItem for primary hits of sample 0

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
  uint depth;       // bounce number, 0 for camera rays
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
  uint pad;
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
  float pad0;
  vec3 ambient;  // multiplies FrameParams.ambient (the paper's ambient term)
  float pad1;
  vec3 mirror;  // perfect mirror reflectance, traced to FrameParams.max_depth
  float pad2;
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
struct Camera {
  vec3 eye;
  uint projection;
  vec3 p0;
  float pad0;
  vec3 du;
  float pad1;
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

// Per-pixel auxiliary outputs of the first sample's camera ray.
struct AovItem {
  float depth;  // distance along the unit camera ray, +inf on a miss
  uint primid;  // Triangle.id, RAIO_NO_HIT (-1 as int) on a miss
  vec3 normal;  // shading normal facing the camera, 0 on a miss
  vec3 albedo;  // material diffuse, 0 on a miss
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
static_assert(sizeof(AovItem) == 32);
static_assert(sizeof(FrameParams) == 80 && offsetof(FrameParams, ambient) == 64);
}  // namespace raio::gpu
#endif

#endif
