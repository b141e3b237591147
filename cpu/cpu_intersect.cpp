// Batch loops over the shared traversal. Serial on purpose: the CPU backend already runs one
// batch per worker, so parallelism lives one level up.
#include "cpu_intersect.h"

#include "kernels/shared/traverse.h"

namespace raio::cpu {

gpu::SceneView scene_view(const PreparedScene& p) {
  auto or_null = [](const auto& x) { return x.empty() ? nullptr : x.data(); };
  gpu::SceneView v;
  v.triangles = p.triangles.data();
  v.nodes = or_null(p.nodes);
  v.normals = or_null(p.normals);
  v.materials = p.materials.data();
  v.lights = or_null(p.lights);
  v.texel_pool = or_null(p.textures.words);
  v.texture_refs = or_null(p.textures.refs);
  v.shading_materials = or_null(p.shading_materials);
  v.uvs = or_null(p.uvs);
  v.colors = or_null(p.colors);
  v.tangents = or_null(p.tangents);
  v.sky = p.sky;
  return v;
}

void intersect_batch(const gpu::SceneView& scene, const gpu::FrameParams& fp,
                     const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    hits[i] = gpu::trace_closest(scene, fp, rays[i].origin, rays[i].dir, rays[i].tmax);
}

std::size_t occluded_batch(const gpu::SceneView& scene, const gpu::FrameParams& fp,
                           const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n) {
  std::size_t tested = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const gpu::ShadowItem& s = shadows[i];
    if (!(s.tmax > 0.0f)) {
      occluded[i] = 0;
      continue;
    }
    ++tested;
    occluded[i] = gpu::trace_any(scene, fp, s.origin, s.dir, s.tmax) ? 1 : 0;
  }
  return tested;
}

}  // namespace raio::cpu
