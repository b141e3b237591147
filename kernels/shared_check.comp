#version 460
// Compiles every shared header as GLSL on each build, so kernels/shared/ stays valid GLSL
// even before a kernel uses a given function. It is never dispatched.
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;

#include "shared/layout.h"
layout(scalar, set = 0, binding = 0) readonly buffer Tris { Triangle triangles[]; };
layout(scalar, set = 0, binding = 1) readonly buffer Nodes { BvhNode nodes[]; };
layout(scalar, set = 0, binding = 2) readonly buffer Norms { TriangleNormals normals[]; };
layout(scalar, set = 0, binding = 3) readonly buffer Mats { Material materials[]; };
layout(scalar, set = 0, binding = 4) readonly buffer Lights { Light lights[]; };
layout(scalar, set = 0, binding = 5) writeonly buffer Rays { RayItem rays[]; };
layout(scalar, set = 0, binding = 6) writeonly buffer Hits { HitItem hits[]; };
layout(scalar, set = 0, binding = 7) readonly buffer Pool { uint pool[]; };
layout(scalar, set = 0, binding = 8) readonly buffer SMats { ShadingMaterial shading_materials[]; };
layout(scalar, set = 0, binding = 9) readonly buffer TRefs { TextureRef texture_refs[]; };
layout(scalar, set = 0, binding = 10) readonly buffer Uvs { TriangleUVs uvs[]; };
layout(scalar, set = 0, binding = 11) readonly buffer Cols { TriangleColors colors[]; };
layout(scalar, set = 0, binding = 12) readonly buffer Tans { TriangleTangents tangents[]; };
layout(scalar, set = 0, binding = 13) uniform SkyBlock { SkyParams sky; };
layout(scalar, push_constant) uniform Push { FrameParams fp; Camera cam_unused; };
#define RAIO_SCENE_PARAMS
#define RAIO_SCENE_ARGS
#define RAIO_TRIANGLE(i) triangles[i]
#define RAIO_NODE(i) nodes[i]
#define RAIO_NORMALS(i) normals[i]
#define RAIO_MATERIAL(i) materials[i]
#define RAIO_LIGHT(i) lights[i]
#define RAIO_POOL_WORD(i) pool[i]
#define RAIO_SHADING_MATERIAL(i) shading_materials[i]
#define RAIO_TEXTURE_REF(i) texture_refs[i]
#define RAIO_UVS(i) uvs[i]
#define RAIO_COLORS(i) colors[i]
#define RAIO_TANGENTS(i) tangents[i]
#define RAIO_SKY sky
#include "shared/stages.h"
#include "shared/tonemap.h"

void main() {
  uint i = gl_GlobalInvocationID.x;
  Camera cam;
  cam.eye = vec3(0.0);
  cam.projection = RAIO_CAMERA_PERSPECTIVE;
  cam.p0 = vec3(-1.0, 1.0, -1.0);
  cam.du = vec3(0.01, 0.0, 0.0);
  cam.dv = vec3(0.0, -0.01, 0.0);
  cam.forward = vec3(0.0, 0.0, -1.0);
  RayItem r = raygen_item(fp, cam, i);
  HitItem h = trace_closest(fp, r.origin, r.dir, r.tmax);
  if (h.prim != RAIO_NO_HIT) {
    SurfacePoint s = shading_point(fp, cam, r, h);
    ShadowItem sh = shadow_item(r, s, 0u);
    if (!trace_any(fp, sh.origin, sh.dir, sh.tmax)) r.throughput += sh.radiance;
    RayItem next;
    if (reflection_item(fp, r, s, next)) r = next;
    AovItem a;
    a.normal = vec3(0.0);
    a.albedo = vec3(0.0);
    a.depth = 0.0;
    a.z = 0.0;
    a.primid = 0u;
    bool pending = aov_add_hit(a, fp, cam, r, h, s, true);
    if (!pending) aov_add_escape(a, fp, cam, r);
    r.throughput += a.normal + a.albedo + vec3(a.z) + shade_ambient(fp, r, s);
  }
  else {
    r.throughput += shade_miss(cam, r);
  }
  r.throughput = tonemap(r.throughput, RAIO_TONEMAP_AGX) + tonemap(r.throughput, RAIO_TONEMAP_PBR_NEUTRAL);
  rays[i] = r;
  hits[i] = h;
}
