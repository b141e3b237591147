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
  p.shading_materials = scene.shading_materials;
  p.uvs = scene.uvs;
  p.colors = scene.colors;
  p.tangents = scene.tangents;
  p.textures = scene.textures;
  p.sky.environment = gpu::RAIO_NO_TEXTURE;
  p.sky.rotation_cos = 1.0f;
  p.sky.scale = 1.0f;
  for (const auto& m : p.materials) {
    if (m.mirror.x > 0.0f || m.mirror.y > 0.0f || m.mirror.z > 0.0f) p.has_mirrors = true;
    if (m.emissive_r > 0.0f || m.emissive_g > 0.0f || m.emissive_b > 0.0f) p.emissive = true;
  }
  for (const auto& t : p.triangles) {
    if (t.flags & (gpu::RAIO_TRI_ALPHA_MASK | gpu::RAIO_TRI_CULL_BACK)) p.hit_filter = true;
    if (t.flags & gpu::RAIO_TRI_VARYING) p.varying = true;
  }
  // A metal whose roughness comes from a texture may be a mirror at some texels.
  for (const auto& sm : p.shading_materials) {
    if (sm.emissive_texture != gpu::RAIO_NO_TEXTURE && (sm.emissive.x > 0 || sm.emissive.y > 0 || sm.emissive.z > 0))
      p.emissive = true;
    if (sm.metallic > 0.0f && sm.metallic_roughness_texture != gpu::RAIO_NO_TEXTURE &&
        (sm.fixed_fields & gpu::RAIO_FIXED_MIRROR) == 0u)
      p.has_mirrors = true;
  }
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

std::uint32_t scene_feature_flags(const PreparedScene& p) {
  std::uint32_t f = 0;
  if (p.varying) f |= gpu::RAIO_FLAG_SHADING_INPUTS;
  if (p.emissive) f |= gpu::RAIO_FLAG_EMISSIVE;
  if (p.hit_filter) f |= gpu::RAIO_FLAG_HIT_FILTER;
  if (p.has_sky) f |= gpu::RAIO_FLAG_SKY;
  if (!p.colors.empty()) f |= gpu::RAIO_FLAG_HAS_COLORS;
  if (!p.tangents.empty()) f |= gpu::RAIO_FLAG_HAS_TANGENTS;
  return f;
}

}  // namespace raio
