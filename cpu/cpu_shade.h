// The CPU raygen and shade stages over a batch. Shade, over rays and their hits: the ambient term into the film, one
// shadow slot per light (slot = ray * light_count + light), the AOV terms (stages.h), the mirror
// rays of the next bounce. The SIMD forms (cpu_shade_lanes.h: 16 items at once with AVX-512, 8
// with AVX2) shade over SoA lanes with the formulas of kernels/shared/shading.h; every form
// produces the same bits.
#pragma once
#include <cstddef>

#include <glm/glm.hpp>

#include "kernels/shared/layout.h"
#include "kernels/shared/scene_access.h"

namespace raio::cpu {

struct ShadeTargets {
  glm::vec4* film = nullptr;           // the device's film, indexed by RayItem.pixel
  gpu::AovItem* aov = nullptr;         // null: this pass adds no AOV terms (shared/stages.h), by pixel
  gpu::ShadowItem* shadows = nullptr;  // n * fp.light_count slots
  gpu::RayItem* next = nullptr;        // null: no mirror rays are queued
  const gpu::Camera* camera = nullptr;  // the frame's camera (sky and texture LOD); required
};

// Returns the number of mirror rays written to t.next. Scenes whose materials vary per hit
// (RAIO_FLAG_SHADING_INPUTS: textures, vertex colours, normal maps) are shaded one item at a
// time whatever `lanes` says: the texture sampling code has no lane form. lanes: 0 picks the widest form the CPU
// runs, 1 forces the one-item-at-a-time form, 8 the AVX2 one, 16 the AVX-512 one (tests compare
// them; raio::Error where the CPU lacks the ISA).
std::size_t shade_batch(const gpu::SceneView& scene, const gpu::FrameParams& fp, const gpu::RayItem* rays,
                        const gpu::HitItem* hits, std::size_t n, const ShadeTargets& t, int lanes = 0);

// The raygen stage: out[i] = raygen_item(fp, cam, first + i) for i < n, P::W pixels at a time
// in the SIMD forms (camera_ray_at on lanes); lanes as for shade_batch.
void raygen_batch(const gpu::FrameParams& fp, const gpu::Camera& cam, std::uint32_t first, std::size_t n,
                  gpu::RayItem* out, int lanes = 0);

std::size_t shade_batch_avx512(const gpu::SceneView& scene, const gpu::FrameParams& fp, const gpu::RayItem* rays,
                               const gpu::HitItem* hits, std::size_t n, const ShadeTargets& t);
std::size_t shade_batch_avx2(const gpu::SceneView& scene, const gpu::FrameParams& fp, const gpu::RayItem* rays,
                             const gpu::HitItem* hits, std::size_t n, const ShadeTargets& t);
void raygen_batch_avx512(const gpu::FrameParams& fp, const gpu::Camera& cam, std::uint32_t first, std::size_t n,
                         gpu::RayItem* out);
void raygen_batch_avx2(const gpu::FrameParams& fp, const gpu::Camera& cam, std::uint32_t first, std::size_t n,
                       gpu::RayItem* out);

}  // namespace raio::cpu
