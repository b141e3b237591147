// How shared code reaches scene buffers. GLSL kernels declare the buffers as globals and
// define these macros before including any traversal or shading header (kernels/bindings.glsl);
// C++ passes a SceneView by reference.
#ifndef RAIO_SCENE_ACCESS_H
#define RAIO_SCENE_ACCESS_H
#include "layout.h"

#ifdef __cplusplus
namespace raio::gpu {
struct SceneView {
  const Triangle* triangles = nullptr;
  const BvhNode* nodes = nullptr;
  const TriangleNormals* normals = nullptr;  // null when the scene has no vertex normals
  const Material* materials = nullptr;
  const Light* lights = nullptr;
};
}  // namespace raio::gpu
#define RAIO_SCENE_PARAMS RAIO_IN(SceneView) scene,
#define RAIO_SCENE_ARGS scene,
#define RAIO_TRIANGLE(i) scene.triangles[i]
#define RAIO_NODE(i) scene.nodes[i]
#define RAIO_NORMALS(i) scene.normals[i]
#define RAIO_MATERIAL(i) scene.materials[i]
#define RAIO_LIGHT(i) scene.lights[i]
#endif

#if !defined(__cplusplus) && !defined(RAIO_TRIANGLE)
#error "define RAIO_SCENE_PARAMS, RAIO_SCENE_ARGS, RAIO_TRIANGLE, ... before including shared code"
#endif

#endif
