// Fits a scene with the acceleration structure it needs: the flat list below the measured
// crossover (docs/accel-crossover.md), a BVH above it, or what --accel forces.
#include "prepared_scene.h"

#include <chrono>
#include <string>

#include <glm/glm.hpp>

#include "bvh_build.h"

namespace raio {

// Measured with bench_embree --crossover (docs/accel-crossover.md): below this many triangles the
// flat list traces a frame faster than the BVH, build time included.
std::uint32_t accel_crossover_triangles() { return 8; }

namespace {

void fit_bvh(PreparedScene& p) {
  auto t0 = std::chrono::steady_clock::now();
  BvhBuildResult r = build_bvh(p.triangles);
  // Leaves reference contiguous ranges: reorder triangles (and nothing else: normals stay
  // indexed by Triangle.id, which keeps the load order).
  std::vector<gpu::Triangle> sorted(p.triangles.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) sorted[i] = p.triangles[r.order[i]];
  p.triangles = std::move(sorted);
  p.nodes = std::move(r.nodes);
  p.bvh = r.stats;
  p.bvh.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  p.uses_bvh = true;
}

}  // namespace

PreparedScene prepare_scene(const Scene& scene, Accel accel) {
  PreparedScene p;
  p.triangles = scene.triangles;
  p.normals = scene.normals;
  p.materials = scene.materials;
  if (p.materials.empty()) p.materials.push_back(default_material());
  p.lights = scene.lights;
  for (const auto& m : p.materials)
    if (m.mirror.x > 0.0f || m.mirror.y > 0.0f || m.mirror.z > 0.0f) p.has_mirrors = true;
  std::size_t n = p.triangles.size();
  std::uint32_t crossover = accel_crossover_triangles();
  switch (accel) {
    case Accel::list:
      p.accel_reason = "flat list (--accel list)";
      break;
    case Accel::bvh:
      p.accel_reason = "BVH (--accel bvh)";
      break;
    case Accel::auto_select:
      p.accel_reason = n < crossover ? "flat list: " + std::to_string(n) + " triangles < crossover " +
                                           std::to_string(crossover)
                                     : "BVH: " + std::to_string(n) + " triangles >= crossover " +
                                           std::to_string(crossover);
      break;
  }
  bool bvh = accel == Accel::bvh || (accel == Accel::auto_select && n >= crossover);
  if (bvh && n > 0) fit_bvh(p);
  return p;
}

}  // namespace raio
