// A small asset repeated on a grid: copies of its triangles with their per-triangle inputs
// (normals, texture coordinates, colours, tangents) and flags, so that a textured or
// cut-out asset of a dozen triangles becomes a scene with a real BVH.
#pragma once
#include <glm/glm.hpp>

#include "engine/scene.h"

namespace raio::test {

// counts.x * counts.y * counts.z copies, copy (i, j, k) moved by (i, j, k) * step. Materials,
// textures and lights are the original's; cameras are dropped (the renderer frames the bounds).
Scene tiled(const Scene& s, glm::ivec3 counts, glm::vec3 step);

}  // namespace raio::test
