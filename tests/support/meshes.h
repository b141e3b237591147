// Meshes generated for tests: closed indexed meshes whose shared vertices are bit-identical
// (watertightness), and triangle soups with degenerate and coincident triangles (BVH
// robustness). Everything is deterministic from its arguments.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "engine/scene.h"
#include "kernels/shared/layout.h"

namespace raio::test {

struct IndexedMesh {
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> faces;  // counter-clockwise seen from outside
};

// Subdivided icosahedron projected on a sphere; 20 * 4^subdivisions faces.
IndexedMesh icosphere(int subdivisions, float radius, glm::vec3 center);
// Cube with each face cut into n x n quads (two triangles each); lattice vertices shared.
IndexedMesh tessellated_cube(int n, float half_size, glm::vec3 center);

// Triangles of a mesh with ids first_id, first_id + 1, ...
std::vector<gpu::Triangle> to_triangles(const IndexedMesh& mesh, std::uint32_t first_id = 0);

// n random triangles of size ~extent/20 inside a cube of side `extent` around center. With
// nasty = true about 5% are zero-area (points, slivers on a line), 5% exact duplicates of an
// earlier triangle and 5% axis-flat (all three vertices share one coordinate).
std::vector<gpu::Triangle> random_soup(std::size_t n, std::uint32_t seed, glm::vec3 center,
                                       float extent, bool nasty);

// A scene holding exactly these triangles (degenerate ones kept, unlike add_triangle), ids
// renumbered in order, bounds computed, one default material.
Scene scene_of(std::vector<gpu::Triangle> triangles);

}  // namespace raio::test
