// The one-item forms of the raygen and shade stages (the shared stage bodies, exactly what the
// GLSL kernels run) and the choice of form.
#include "cpu_shade.h"

#include <string>

#include "cpu_intersect.h"
#include "engine/error.h"
#include "kernels/shared/stages.h"

namespace raio::cpu {

namespace {

template <bool Inputs>
std::size_t shade_items(const gpu::SceneView& view, const gpu::FrameParams& frame, const gpu::RayItem* rays,
                        const gpu::HitItem* hits, std::size_t n, const ShadeTargets& t) {
  // Copies no store in the loop can alias: the shared formulas read their fields per item.
  const gpu::FrameParams fp = frame;
  const gpu::Camera cam = *t.camera;
  const gpu::SceneView scene = view;
  const std::uint32_t lights = fp.light_count;
  std::size_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const gpu::RayItem& ray = rays[i];
    const gpu::HitItem& hit = hits[i];
    const std::size_t px = ray.pixel;
    if (hit.prim == gpu::RAIO_NO_HIT) {
      if (t.aov && gpu::aov_pending(ray)) gpu::aov_add_escape(scene, t.aov[px], fp, cam, ray);
      if (fp.flags & gpu::RAIO_FLAG_SKY) t.film[px] += glm::vec4(gpu::shade_miss(scene, cam, ray), 0.0f);
      for (std::uint32_t l = 0; l < lights; ++l) {
        gpu::ShadowItem& sh = t.shadows[i * lights + l];
        sh.tmax = 0.0f;
        sh.radiance = glm::vec3(0.0f);
        sh.pixel = ray.pixel;
      }
      continue;
    }
    gpu::SurfacePoint s = gpu::surface_at(scene, fp, ray, hit);
    if constexpr (Inputs) gpu::apply_shading_inputs(scene, fp.flags, cam, ray, hit, scene.triangles[hit.prim], s);
    t.film[px] += glm::vec4(gpu::shade_ambient(scene, fp, ray, s), gpu::film_coverage(ray));
    for (std::uint32_t l = 0; l < lights; ++l) t.shadows[i * lights + l] = gpu::shadow_item(scene, ray, s, l);
    gpu::RayItem r2;
    const bool reflected = t.next && gpu::reflection_item(scene, fp, ray, s, r2);
    if (t.aov && gpu::aov_add_hit(t.aov[px], fp, cam, ray, hit, s, reflected)) r2.depth |= gpu::RAIO_DEPTH_AOV_PENDING;
    if (reflected) t.next[next++] = r2;
  }
  return next;
}

}  // namespace

namespace {
int pick_lanes(int lanes) {
  if (lanes == 0) lanes = cpu_has_avx512() ? 16 : cpu_has_avx2() ? 8 : 1;
  if ((lanes == 16 && !cpu_has_avx512()) || (lanes == 8 && !cpu_has_avx2()) || (lanes != 1 && lanes != 8 && lanes != 16))
    throw Error("cpu shade", std::to_string(lanes) + " lanes are not available on this CPU");
  return lanes;
}
}  // namespace

void raygen_batch(const gpu::FrameParams& fp, const gpu::Camera& cam, std::uint32_t first, std::size_t n,
                  gpu::RayItem* out, int lanes) {
  lanes = pick_lanes(lanes);
  if (lanes == 16) return raygen_batch_avx512(fp, cam, first, n, out);
  if (lanes == 8) return raygen_batch_avx2(fp, cam, first, n, out);
  for (std::size_t i = 0; i < n; ++i) out[i] = gpu::raygen_item(fp, cam, first + std::uint32_t(i));
}

std::size_t shade_batch(const gpu::SceneView& scene, const gpu::FrameParams& fp, const gpu::RayItem* rays,
                        const gpu::HitItem* hits, std::size_t n, const ShadeTargets& t, int lanes) {
  lanes = pick_lanes(lanes);
  // The per-hit material evaluation is decided once per pass, not per item.
  if (fp.flags & gpu::RAIO_FLAG_SHADING_INPUTS) return shade_items<true>(scene, fp, rays, hits, n, t);
  if (lanes == 16) return shade_batch_avx512(scene, fp, rays, hits, n, t);
  if (lanes == 8) return shade_batch_avx2(scene, fp, rays, hits, n, t);
  return shade_items<false>(scene, fp, rays, hits, n, t);
}

}  // namespace raio::cpu
