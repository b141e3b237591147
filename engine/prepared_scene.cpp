#include "prepared_scene.h"

#include <glm/glm.hpp>

namespace raio {

std::uint32_t accel_crossover_triangles() { return 0xffffffffu; }

PreparedScene prepare_scene(const Scene& scene, Accel accel) {
  PreparedScene p;
  p.triangles = scene.triangles;
  p.normals = scene.normals;
  p.materials = scene.materials;
  if (p.materials.empty()) p.materials.push_back(default_material());
  p.lights = scene.lights;
  for (const auto& m : p.materials)
    if (m.mirror.x > 0.0f || m.mirror.y > 0.0f || m.mirror.z > 0.0f) p.has_mirrors = true;
  (void)accel;
  p.accel_reason = "flat list";
  return p;
}

}  // namespace raio
