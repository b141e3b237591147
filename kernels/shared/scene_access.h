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
  // Textured / vertex-coloured scenes only (RAIO_FLAG_SHADING_INPUTS), else null.
  const uint* texel_pool = nullptr;
  const ShadingMaterial* shading_materials = nullptr;
  const TextureRef* texture_refs = nullptr;
  const TriangleUVs* uvs = nullptr;
  const TriangleColors* colors = nullptr;
  const TriangleTangents* tangents = nullptr;
  SkyParams sky{};
};
}  // namespace raio::gpu
#define RAIO_SCENE_PARAMS RAIO_IN(SceneView) scene,
#define RAIO_SCENE_ARGS scene,
#define RAIO_TRIANGLE(i) scene.triangles[i]
#define RAIO_NODE(i) scene.nodes[i]
#define RAIO_NORMALS(i) scene.normals[i]
#define RAIO_MATERIAL(i) scene.materials[i]
#define RAIO_LIGHT(i) scene.lights[i]
#define RAIO_POOL_WORD(i) scene.texel_pool[i]
#define RAIO_SHADING_MATERIAL(i) scene.shading_materials[i]
#define RAIO_TEXTURE_REF(i) scene.texture_refs[i]
#define RAIO_UVS(i) scene.uvs[i]
#define RAIO_COLORS(i) scene.colors[i]
#define RAIO_TANGENTS(i) scene.tangents[i]
#define RAIO_SKY scene.sky
// For functions that keep the scene parameter for a uniform signature but read nothing of it.
#define RAIO_SCENE_UNUSED (void)scene;
#endif
#ifndef RAIO_SCENE_UNUSED
#define RAIO_SCENE_UNUSED
#endif

#if !defined(__cplusplus) && !defined(RAIO_TRIANGLE)
#error "define RAIO_SCENE_PARAMS, RAIO_SCENE_ARGS, RAIO_TRIANGLE, ... before including shared code"
#endif

#endif
