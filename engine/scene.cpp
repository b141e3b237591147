#include "scene.h"

#include <cmath>

namespace raio {

gpu::Material default_material() {
  gpu::Material m{};
  m.diffuse = glm::vec3(0.8f);
  m.shininess = 1.0f;
  m.specular = glm::vec3(0.0f);
  m.ambient = glm::vec3(0.8f);
  m.mirror = glm::vec3(0.0f);
  return m;
}

namespace {
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

void add_triangle(Scene& scene, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
                  std::uint32_t material, const gpu::TriangleNormals* normals) {
  if (!finite(a) || !finite(b) || !finite(c)) {
    ++scene.dropped_nonfinite;
    return;
  }
  glm::vec3 n = glm::cross(b - a, c - a);
  // Zero area in float: no ray can hit it with a well-defined normal.
  if (!(glm::dot(n, n) > 0.0f) || !finite(n)) {
    ++scene.dropped_degenerate;
    return;
  }
  gpu::Triangle t{};
  t.v0 = a;
  t.v1 = b;
  t.v2 = c;
  t.id = static_cast<std::uint32_t>(scene.triangles.size());
  t.material = material;
  scene.triangles.push_back(t);
  if (normals) scene.normals.push_back(*normals);
  scene.bounds.extend(a);
  scene.bounds.extend(b);
  scene.bounds.extend(c);
}

}  // namespace raio
