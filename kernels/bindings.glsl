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
#define inversesqrt(x) (1.0 / sqrt(x))
#define normalize(v) ((v) * (1.0 / sqrt(dot((v), (v)))))

// A bookkeeping kernel defines RAIO_LOCAL_SIZE_SET and declares its own size.
#ifndef RAIO_LOCAL_SIZE_SET
layout(local_size_x = RAIO_WORKGROUP_SIZE) in;
#endif

layout(constant_id = RAIO_SPEC_FLAGS) const uint SPEC_FLAGS = 0u;
layout(constant_id = RAIO_SPEC_LIGHT_COUNT) const uint SPEC_LIGHT_COUNT = 0u;
layout(constant_id = RAIO_SPEC_HAS_OUTPUT_QUEUE) const bool SPEC_HAS_OUTPUT_QUEUE = false;

layout(scalar, set = 0, binding = RAIO_BIND_TRIANGLES) readonly buffer Tris { Triangle triangles[]; };
layout(scalar, set = 0, binding = RAIO_BIND_NODES) readonly buffer Nodes { BvhNode nodes[]; };
layout(scalar, set = 0, binding = RAIO_BIND_NORMALS) readonly buffer Norms { TriangleNormals normals[]; };
layout(scalar, set = 0, binding = RAIO_BIND_MATERIALS) readonly buffer Mats { Material materials[]; };
layout(scalar, set = 0, binding = RAIO_BIND_LIGHTS) readonly buffer Lights { Light lights[]; };
layout(scalar, set = 0, binding = RAIO_BIND_CAMERA) uniform CameraBlock { Camera camera; };
layout(scalar, set = 0, binding = RAIO_BIND_FILM) buffer Film { vec4 film[]; };
layout(scalar, set = 0, binding = RAIO_BIND_AOV) buffer Aov { AovItem aov[]; };
layout(scalar, set = 0, binding = RAIO_BIND_RAYS_IN) buffer RaysIn { RayItem rays_in[]; };
layout(scalar, set = 0, binding = RAIO_BIND_RAYS_OUT) buffer RaysOut { RayItem rays_out[]; };
layout(scalar, set = 0, binding = RAIO_BIND_HITS) buffer Hits { HitItem hits[]; };
layout(scalar, set = 0, binding = RAIO_BIND_SHADOWS) buffer Shadows { ShadowItem shadows[]; };
layout(scalar, set = 0, binding = RAIO_BIND_COUNTERS) buffer Counters { uint counters[]; };
layout(scalar, set = 0, binding = RAIO_BIND_DISPATCH) buffer Dispatch { uvec3 dispatch_args[]; };

layout(scalar, push_constant) uniform Push {
  FrameParams push_fp;
  PassParams pass;
};

#define RAIO_SCENE_PARAMS
#define RAIO_SCENE_ARGS
#define RAIO_TRIANGLE(i) triangles[i]
#define RAIO_NODE(i) nodes[i]
#define RAIO_NORMALS(i) normals[i]
#define RAIO_MATERIAL(i) materials[i]
#define RAIO_LIGHT(i) lights[i]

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
  return pass.bounce == 0u ? f.tile_pixels : counters[RAIO_COUNTER_QUEUE + pass.bounce];
}
