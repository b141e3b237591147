// The shade stage P::W items at a time: rays, hits, triangles, normals and materials gathered
// into SoA lanes, kernels/shared/shading.h's formulas (hit_geometry, shading_normal, shadow_ray
// with light_incident and phong_brdf) run on the lane types of cpu_lanes.h: the very formulas
// the one-item form and the GLSL shade kernel run. Misses, the AOV and mirror rays (rare or
// per-pixel bookkeeping) take the one-item stage bodies lane by lane, fed the lanes' own surface
// point. Included by cpu_shade_avx512.cpp and cpu_shade_avx2.cpp after their policy alias P, lane
// types and their second inclusion of shading.h in raio::gpu::(anonymous)::lanes, once each.
#pragma once

namespace raio::cpu {
namespace {

inline LaneFloat gather_f(P::M m, const void* base, P::I idx, int word) {
  return LaneFloat(P::fgather(m, static_cast<const float*>(base) + word, idx));
}
inline LaneVec3 gather_3(P::M m, const void* base, P::I idx, int word) {
  return LaneVec3(gather_f(m, base, idx, word), gather_f(m, base, idx, word + 1), gather_f(m, base, idx, word + 2));
}

struct Lanes3 {
  static constexpr int W = P::W;
  alignas(64) float c[3][W];
  explicit Lanes3(const LaneVec3& v) {
    P::store(c[0], v.x.v);
    P::store(c[1], v.y.v);
    P::store(c[2], v.z.v);
  }
  glm::vec3 operator[](int l) const { return glm::vec3(c[0][l], c[1][l], c[2][l]); }
};

// The one-item form's miss: the AOV of a pending ray, the sky, empty shadow slots.
void miss(const gpu::SceneView& scene, const gpu::FrameParams& fp, const gpu::RayItem& ray, std::size_t i,
          const ShadeTargets& t) {
  const std::size_t px = ray.pixel;
  if (t.aov && gpu::aov_pending(ray)) gpu::aov_add_escape(scene, t.aov[px], fp, *t.camera, ray);
  if (fp.flags & gpu::RAIO_FLAG_SKY) t.film[px] += glm::vec4(gpu::shade_miss(scene, *t.camera, ray), 0.0f);
  for (std::uint32_t l = 0; l < fp.light_count; ++l) {
    gpu::ShadowItem& sh = t.shadows[i * fp.light_count + l];
    sh.tmax = 0.0f;
    sh.radiance = glm::vec3(0.0f);
    sh.pixel = ray.pixel;
  }
}

// The shade stage over P::W items at a time (see cpu_shade.h).
std::size_t shade_lanes(const gpu::SceneView& scene, const gpu::FrameParams& fp, const gpu::RayItem* rays,
                        const gpu::HitItem* hits, std::size_t n, const ShadeTargets& t) {
  using F = LaneFloat;
  using V3 = LaneVec3;
  using M = P::M;
  using I = P::I;
  constexpr int W = P::W;
  constexpr int kRayWords = sizeof(gpu::RayItem) / 4, kHitWords = sizeof(gpu::HitItem) / 4;
  constexpr int kTriWords = sizeof(gpu::Triangle) / 4, kNormWords = sizeof(gpu::TriangleNormals) / 4;
  constexpr int kMatWords = sizeof(gpu::Material) / 4;
  static_assert(offsetof(gpu::RayItem, dir) == 16 && offsetof(gpu::RayItem, throughput) == 32);
  static_assert(offsetof(gpu::HitItem, u) == 4 && offsetof(gpu::HitItem, prim) == 12);
  static_assert(offsetof(gpu::Triangle, id) == 12 && offsetof(gpu::Triangle, material) == 28);
  static_assert(offsetof(gpu::Material, shininess) == 12 && offsetof(gpu::Material, specular) == 16 &&
                offsetof(gpu::Material, ambient) == 32 &&
                offsetof(gpu::Material, emissive_r) == 28 && offsetof(gpu::Material, emissive_g) == 44 &&
                offsetof(gpu::Material, emissive_b) == 60);
  const std::uint32_t lights = fp.light_count;
  const bool normals = (fp.flags & gpu::RAIO_FLAG_HAS_NORMALS) != 0u;
  alignas(64) std::int32_t lane_ids[W];
  for (int l = 0; l < W; ++l) lane_ids[l] = l;
  const I lane = P::iload(lane_ids);
  const I ray_idx = P::imul(lane, kRayWords), hit_idx = P::imul(lane, kHitWords);
  std::size_t next = 0;
  for (std::size_t i0 = 0; i0 < n; i0 += W) {
    const int cnt = int(std::min<std::size_t>(W, n - i0));
    const M valid = P::mask_of(cnt == W ? (1u << W) - 1u : (1u << cnt) - 1u);
    const gpu::RayItem* rg = rays + i0;
    const gpu::HitItem* hg = hits + i0;
    const I prim = P::igather(valid, reinterpret_cast<const float*>(hg) + 3, hit_idx);
    const M hit = P::mandn(valid, P::icmpeq(prim, P::iset1(-1)));
    const unsigned hit_bits = P::bits(hit);
    for (unsigned m = P::bits(valid) & ~hit_bits; m; m &= m - 1) {
      const int l = __builtin_ctz(m);
      miss(scene, fp, rg[l], i0 + l, t);
    }
    if (!hit_bits) continue;
    const F u = gather_f(hit, hg, hit_idx, 1), v = gather_f(hit, hg, hit_idx, 2);
    const V3 dir = gather_3(hit, rg, ray_idx, 4), thr = gather_3(hit, rg, ray_idx, 8);
    const I tri_idx = P::imul(prim, kTriWords);
    const V3 v0 = gather_3(hit, scene.triangles, tri_idx, 0), v1 = gather_3(hit, scene.triangles, tri_idx, 4),
             v2 = gather_3(hit, scene.triangles, tri_idx, 8);
    const I id = P::igather(hit, reinterpret_cast<const float*>(scene.triangles) + 3, tri_idx);
    const I mat = P::igather(hit, reinterpret_cast<const float*>(scene.triangles) + 7, tri_idx);
    V3 ng;
    const V3 p = gpu::lanes::hit_geometry(v0, v1, v2, u, v, dir, ng);
    V3 ns = ng;
    if (normals) {
      const I nidx = P::imul(id, kNormWords);
      ns = gpu::lanes::shading_normal(gather_3(hit, scene.normals, nidx, 0), gather_3(hit, scene.normals, nidx, 3),
                                      gather_3(hit, scene.normals, nidx, 6), u, v, ng);
    }
    // One material for the whole group is the common case: broadcast it instead of gathering.
    alignas(64) std::uint32_t mats[W];
    P::istore(mats, mat);
    const std::uint32_t m0 = mats[__builtin_ctz(hit_bits)];
    const bool emissive = (fp.flags & gpu::RAIO_FLAG_EMISSIVE) != 0u;
    V3 kd, ks, amb, em;
    F shin;
    if ((P::bits(P::icmpeq(mat, P::iset1(int(m0)))) & hit_bits) == hit_bits) {
      const gpu::Material& m = scene.materials[m0];
      kd = V3(m.diffuse);
      ks = V3(m.specular);
      amb = V3(m.ambient);
      shin = F(m.shininess);
      em = V3(gpu::material_emissive(m));
    } else {
      const I midx = P::imul(mat, kMatWords);
      kd = gather_3(hit, scene.materials, midx, 0);
      ks = gather_3(hit, scene.materials, midx, 4);
      amb = gather_3(hit, scene.materials, midx, 8);
      shin = gather_f(hit, scene.materials, midx, 3);
      if (emissive)
        em = V3(gather_f(hit, scene.materials, midx, 7), gather_f(hit, scene.materials, midx, 11),
                gather_f(hit, scene.materials, midx, 15));
    }
    // shade_ambient: throughput * (material ambient * the frame's ambient light + emission).
    const Lanes3 ambient(emissive ? thr * (amb * V3(fp.ambient) + em) : thr * amb * V3(fp.ambient));
    for (unsigned m = hit_bits; m; m &= m - 1) {
      const int l = __builtin_ctz(m);
      t.film[rg[l].pixel] += glm::vec4(ambient[l], gpu::film_coverage(rg[l]));
    }
    for (std::uint32_t li = 0; li < lights; ++li) {
      V3 so, sd, rad;
      F tmax;
      gpu::lanes::shadow_ray(scene.lights[li], p, ng, ns, dir, thr, kd, ks, shin, so, sd, tmax, rad);
      const Lanes3 o3(so), d3(sd), r3(rad);
      alignas(64) float tm[W];
      P::store(tm, tmax.v);
      for (unsigned m = hit_bits; m; m &= m - 1) {
        const int l = __builtin_ctz(m);
        gpu::ShadowItem& sh = t.shadows[(i0 + l) * lights + li];
        sh.origin = o3[l];
        sh.tmax = tm[l];
        sh.dir = d3[l];
        sh.pixel = rg[l].pixel;
        sh.radiance = r3[l];
        sh.pad = 0u;
      }
    }
    if (t.aov || t.next) {
      const Lanes3 p3(p), ng3(ng), ns3(ns);
      alignas(64) std::uint32_t ids[W];
      P::istore(ids, id);
      for (unsigned m = hit_bits; m; m &= m - 1) {
        const int l = __builtin_ctz(m);
        const gpu::SurfacePoint s{p3[l], ng3[l], ns3[l], mats[l], ids[l], scene.materials[mats[l]], 0.0f};
        gpu::RayItem r2;
        const bool reflected = t.next && gpu::reflection_item(scene, fp, rg[l], s, r2);
        if (t.aov && gpu::aov_add_hit(t.aov[rg[l].pixel], fp, *t.camera, rg[l], hg[l], s, reflected))
          r2.depth |= gpu::RAIO_DEPTH_AOV_PENDING;
        if (reflected) t.next[next++] = r2;
      }
    }
  }
  return next;
}

// raygen_item over P::W pixels at a time: each pixel's place in the image and film (tile_pixel)
// and (above 1 spp, or with progressive samples) its jitter come from the one-item code's
// integer and rng functions lane by lane; the camera ray, the stage's float work, from
// camera_ray_at on lanes.
void raygen_lanes(const gpu::FrameParams& fp, const gpu::Camera& cam, std::uint32_t first, std::size_t n,
                  gpu::RayItem* out) {
  constexpr int W = P::W;
  alignas(64) float x[W], y[W];
  std::uint32_t film[W];
  for (std::size_t i0 = 0; i0 < n; i0 += W) {
    const int cnt = int(std::min<std::size_t>(W, n - i0));
    for (int l = 0; l < W; ++l) {
      x[l] = y[l] = 0.5f;
      if (l >= cnt) continue;
      const glm::uvec3 p = gpu::tile_pixel(fp, first + std::uint32_t(i0) + std::uint32_t(l));
      // sample_offset's pixel centre at 1 spp without the rng; progressive samples (a time
      // limit) move at any spp.
      glm::vec2 off(0.5f, 0.5f);
      if (fp.spp > 1u || (fp.flags & gpu::RAIO_FLAG_PROGRESSIVE) != 0u) off = gpu::pixel_sample_offset(fp, p.x, p.y);
      x[l] = float(p.x) + off.x;
      y[l] = float(p.y) + off.y;
      film[l] = p.z;
    }
    LaneVec3 o, d;
    gpu::lanes::camera_ray_at(cam, LaneFloat(P::load(x)), LaneFloat(P::load(y)), o, d);
    const Lanes3 o3(o), d3(d);
    for (int l = 0; l < cnt; ++l) {
      gpu::RayItem& r = out[i0 + std::size_t(l)];
      r.origin = o3[l];
      r.tmax = gpu::RAIO_FAR;
      r.dir = d3[l];
      r.pixel = film[l];
      r.throughput = glm::vec3(1.0f);
      r.depth = 0u;
    }
  }
}

}  // namespace
}  // namespace raio::cpu

